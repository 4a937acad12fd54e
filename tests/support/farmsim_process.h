#pragma once
// Runs the farmsim command line (FARMSIM_EXE) through the shell and keeps what it printed.
#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace farm::test {

struct Outcome {
  int exit_code = -1;
  std::string output;  // standard output and standard error
};

inline Outcome run_farmsim(const std::string& args) {
  const std::string cmd = std::string(FARMSIM_EXE) + " " + args + " 2>&1";
  Outcome o;
  FILE* p = popen(cmd.c_str(), "r");
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) o.output += buf;
  const int status = pclose(p);
  o.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return o;
}

}  // namespace farm::test
