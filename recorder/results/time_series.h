#pragma once
// TimeSeries: the recorded channels of a run, one column per channel, names in OpenFAST style
// with units (`GenPwr_kW`). Output units are converted here, at the edge; the simulation
// records SI values through `Channel` descriptors that carry the conversion factor.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace farm::sim {

class TimeSeries {
 public:
  explicit TimeSeries(std::vector<std::string> names);
  void append(const std::vector<double>& row);
  std::size_t rows() const { return columns_.empty() ? 0 : columns_[0].size(); }
  const std::vector<std::string>& names() const { return names_; }
  const std::vector<double>& column(const std::string& name) const;
  const std::vector<std::vector<double>>& columns() const { return columns_; }
  // XXH3-64 of every value's bytes, row by row: two runs agree on it iff they are bit-identical.
  std::uint64_t hash() const;
  void write_csv(const std::filesystem::path& file) const;

 private:
  std::vector<std::string> names_;
  std::vector<std::vector<double>> columns_;
};

std::string hex64(std::uint64_t v);

}  // namespace farm::sim
