#include "recorder/results/time_series.h"

#include <xxhash.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace farm::sim {

void ChannelStats::add(double x) {
  if (n == 0) {
    min = max = x;
  } else {
    min = std::min(min, x);
    max = std::max(max, x);
  }
  ++n;
  sum += x;
  const double delta = x - welford_mean;
  welford_mean += delta / static_cast<double>(n);
  m2 += delta * (x - welford_mean);
}

double ChannelStats::std_dev() const {
  return n > 1 ? std::sqrt(m2 / static_cast<double>(n - 1)) : 0.0;
}

void TimeSeries::HashStateDeleter::operator()(XXH3_state_s* s) const {
  XXH3_freeState(s);
}

TimeSeries::TimeSeries(std::vector<std::string> names)
    : TimeSeries(std::move(names), SeriesStorage{{}, true}) {}

TimeSeries::TimeSeries(std::vector<std::string> names, SeriesStorage storage)
    : names_(std::move(names)),
      keep_columns_(storage.keep_columns),
      columns_(storage.keep_columns ? names_.size() : 0),
      stats_(names_.size()),
      hash_(XXH3_createState()),
      csv_file_(std::move(storage.csv_file)) {
  if (!hash_) throw std::bad_alloc();
  XXH3_64bits_reset(hash_.get());
  for (const auto& n : names_) XXH3_64bits_update(hash_.get(), n.data(), n.size());
  if (csv_file_.empty()) return;
  csv_ = std::fopen(csv_file_.c_str(), "w");
  if (!csv_) throw std::runtime_error("cannot write " + csv_file_.string());
  std::setvbuf(csv_, nullptr, _IOFBF, 1 << 16);
  for (std::size_t i = 0; i < names_.size(); ++i) {
    line_ += i ? "," : "";
    line_ += names_[i];
  }
  line_ += '\n';
  std::fwrite(line_.data(), 1, line_.size(), csv_);
}

TimeSeries::TimeSeries(TimeSeries&& o) noexcept
    : names_(std::move(o.names_)),
      keep_columns_(o.keep_columns_),
      rows_(o.rows_),
      columns_(std::move(o.columns_)),
      stats_(std::move(o.stats_)),
      hash_(std::move(o.hash_)),
      csv_file_(std::move(o.csv_file_)),
      csv_(o.csv_),
      line_(std::move(o.line_)) {
  o.csv_ = nullptr;
}

TimeSeries& TimeSeries::operator=(TimeSeries&& o) noexcept {
  if (this == &o) return *this;
  if (csv_) std::fclose(csv_);
  names_ = std::move(o.names_);
  keep_columns_ = o.keep_columns_;
  rows_ = o.rows_;
  columns_ = std::move(o.columns_);
  stats_ = std::move(o.stats_);
  hash_ = std::move(o.hash_);
  csv_file_ = std::move(o.csv_file_);
  csv_ = o.csv_;
  line_ = std::move(o.line_);
  o.csv_ = nullptr;
  return *this;
}

TimeSeries::~TimeSeries() {
  if (csv_) std::fclose(csv_);
}

void TimeSeries::append(const std::vector<double>& row) {
  if (row.size() != names_.size()) throw std::logic_error("TimeSeries: row size mismatch");
  for (std::size_t i = 0; i < row.size(); ++i) stats_[i].add(row[i]);
  XXH3_64bits_update(hash_.get(), row.data(), row.size() * sizeof(double));
  if (keep_columns_)
    for (std::size_t i = 0; i < row.size(); ++i) columns_[i].push_back(row[i]);
  if (csv_) {
    line_.clear();
    char value[32];
    for (std::size_t i = 0; i < row.size(); ++i) {
      const int n = std::snprintf(value, sizeof value, "%s%.10g", i ? "," : "", row[i]);
      line_.append(value, static_cast<std::size_t>(n));
    }
    line_ += '\n';
    if (std::fwrite(line_.data(), 1, line_.size(), csv_) != line_.size())
      throw std::runtime_error("error writing " + csv_file_.string());
  }
  ++rows_;
}

const std::vector<std::vector<double>>& TimeSeries::columns() const {
  if (!keep_columns_)
    throw std::logic_error(
        "TimeSeries: the columns were not kept (SeriesStorage::keep_columns); this series was "
        "written to " +
        (csv_file_.empty() ? std::string("no file") : csv_file_.string()));
  return columns_;
}

const std::vector<double>& TimeSeries::column(const std::string& name) const {
  const auto& c = columns();
  for (std::size_t i = 0; i < names_.size(); ++i)
    if (names_[i] == name) return c[i];
  throw std::out_of_range("TimeSeries: no channel " + name);
}

std::uint64_t TimeSeries::hash() const {
  return XXH3_64bits_digest(hash_.get());
}

void TimeSeries::close_csv() {
  if (!csv_) return;
  const bool failed = std::ferror(csv_) != 0;
  const bool closed = std::fclose(csv_) == 0;
  csv_ = nullptr;
  if (failed || !closed) throw std::runtime_error("error writing " + csv_file_.string());
}

void TimeSeries::write_csv(const std::filesystem::path& file) const {
  const auto& c = columns();
  std::FILE* f = std::fopen(file.c_str(), "w");
  if (!f) throw std::runtime_error("cannot write " + file.string());
  for (std::size_t i = 0; i < names_.size(); ++i)
    std::fprintf(f, "%s%s", i ? "," : "", names_[i].c_str());
  std::fputc('\n', f);
  for (std::size_t r = 0; r < rows_; ++r) {
    for (std::size_t i = 0; i < c.size(); ++i) std::fprintf(f, "%s%.10g", i ? "," : "", c[i][r]);
    std::fputc('\n', f);
  }
  if (std::fclose(f) != 0) throw std::runtime_error("error writing " + file.string());
}

std::string hex64(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

}  // namespace farm::sim
