#include "recorder/results/time_series.h"

#include <xxhash.h>

#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace farm::sim {

TimeSeries::TimeSeries(std::vector<std::string> names)
    : names_(std::move(names)), columns_(names_.size()) {}

void TimeSeries::append(const std::vector<double>& row) {
  if (row.size() != columns_.size()) throw std::logic_error("TimeSeries: row size mismatch");
  for (std::size_t i = 0; i < row.size(); ++i) columns_[i].push_back(row[i]);
}

const std::vector<double>& TimeSeries::column(const std::string& name) const {
  for (std::size_t i = 0; i < names_.size(); ++i)
    if (names_[i] == name) return columns_[i];
  throw std::out_of_range("TimeSeries: no channel " + name);
}

std::uint64_t TimeSeries::hash() const {
  XXH3_state_t* st = XXH3_createState();
  XXH3_64bits_reset(st);
  for (const auto& n : names_) XXH3_64bits_update(st, n.data(), n.size());
  for (std::size_t r = 0; r < rows(); ++r)
    for (const auto& c : columns_) XXH3_64bits_update(st, &c[r], sizeof(double));
  const std::uint64_t h = XXH3_64bits_digest(st);
  XXH3_freeState(st);
  return h;
}

void TimeSeries::write_csv(const std::filesystem::path& file) const {
  std::FILE* f = std::fopen(file.c_str(), "w");
  if (!f) throw std::runtime_error("cannot write " + file.string());
  for (std::size_t i = 0; i < names_.size(); ++i)
    std::fprintf(f, "%s%s", i ? "," : "", names_[i].c_str());
  std::fputc('\n', f);
  for (std::size_t r = 0; r < rows(); ++r) {
    for (std::size_t i = 0; i < columns_.size(); ++i) {
      std::fprintf(f, "%s%.10g", i ? "," : "", columns_[i][r]);
    }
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
