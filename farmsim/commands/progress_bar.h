#pragma once
// A one-line progress bar on a terminal for long runs; silent otherwise, so that logs and CI
// output stay clean.
#include <unistd.h>

#include <cstdio>

namespace farm::cli {

class ProgressBar {
 public:
  explicit ProgressBar(bool enabled) : enabled_(enabled && isatty(STDERR_FILENO)) {}
  void update(long step, long total) {
    if (!enabled_ || total <= 0) return;
    const int percent = static_cast<int>(100 * step / total);
    if (percent == last_percent_) return;
    last_percent_ = percent;
    const int width = 40, filled = width * percent / 100;
    std::fprintf(stderr, "\r[%.*s%*s] %3d%%", filled, "########################################",
                 width - filled, "", percent);
    if (step >= total) std::fputc('\n', stderr);
    std::fflush(stderr);
  }

 private:
  bool enabled_;
  int last_percent_ = -1;
};

}  // namespace farm::cli
