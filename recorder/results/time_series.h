#pragma once
// TimeSeries: the recorded channels of a run, one row per output step, names in OpenFAST style
// with units (`GenPwr_kW`). Output units are converted at the edge; the simulation records SI
// values through `Channel` descriptors that carry the conversion factor.
//
// A series is a sink: every appended row goes, as it comes, to
//   - its CSV file, when it has one (SeriesStorage::csv_file): the header line, then one line a
//     row, every value printed "%.10g", comma separated; close_csv() flushes and closes it;
//   - its hash: XXH3-64 over the names' bytes, then every value's 8 bytes row by row;
//   - per-channel statistics (ChannelStats, below);
//   - its columns in memory, only when SeriesStorage::keep_columns.
// So a series written to disk holds O(1) rows in memory whatever the run's duration; one that
// keeps its columns (library callers that read them: studies, tests) grows with it.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

struct XXH3_state_s;

namespace farm::sim {

// Streaming statistics of one channel. min, max and the mean (sum / n, the values summed in row
// order) are what a pass over the whole column gives, bit for bit; the standard deviation is
// accumulated with Welford's update (mean_k = mean_{k-1} + (x - mean_{k-1}) / k,
// M2_k = M2_{k-1} + (x - mean_{k-1}) (x - mean_k), std = sqrt(M2 / (n - 1))), which may differ
// from the two-pass formula in the last bits.
struct ChannelStats {
  long n = 0;
  double min = 0, max = 0, sum = 0;
  double welford_mean = 0, m2 = 0;
  void add(double x);
  double mean() const { return n > 0 ? sum / static_cast<double>(n) : 0.0; }
  double std_dev() const;  // sample standard deviation; 0 for fewer than two values
};

// Where a series' rows go. An empty csv_file: no file.
struct SeriesStorage {
  std::filesystem::path csv_file;
  bool keep_columns = false;
};

// Where a run's series go: CSV files in `dir` (the run's staging folder; the file names are the
// results folder's: timeseries.csv, farm.csv, turbine_NN.csv), columns kept in memory, or both.
struct SeriesOutput {
  std::filesystem::path dir;  // empty: no CSV files
  bool keep_columns = false;
  // Columns in memory, no file: for callers that read the columns after the run.
  static SeriesOutput in_memory() { return {{}, true}; }
  // CSV files in `dir`, rows written as they come, nothing kept: what `farmsim run` does.
  static SeriesOutput to_folder(std::filesystem::path dir) { return {std::move(dir), false}; }
  SeriesStorage storage(const std::string& file_name) const {
    return {dir.empty() ? std::filesystem::path{} : dir / file_name, keep_columns};
  }
};

class TimeSeries {
 public:
  // Columns kept in memory, no file.
  explicit TimeSeries(std::vector<std::string> names);
  // Throws std::runtime_error naming the file if the CSV file cannot be created.
  TimeSeries(std::vector<std::string> names, SeriesStorage storage);
  TimeSeries(TimeSeries&&) noexcept;
  TimeSeries& operator=(TimeSeries&&) noexcept;
  ~TimeSeries();

  // Throws std::logic_error if the row's size is not the number of channels, std::runtime_error
  // (naming the file) if the CSV cannot be written.
  void append(const std::vector<double>& row);
  std::size_t rows() const { return rows_; }
  // Rows held in memory: rows() when the columns are kept, else 0.
  std::size_t rows_in_memory() const { return columns_.empty() ? 0 : columns_[0].size(); }
  const std::vector<std::string>& names() const { return names_; }
  bool keeps_columns() const { return keep_columns_; }
  // Throw std::logic_error unless the columns are kept.
  const std::vector<double>& column(const std::string& name) const;
  const std::vector<std::vector<double>>& columns() const;
  const std::vector<ChannelStats>& statistics() const { return stats_; }
  // XXH3-64 of every value's bytes, row by row: two runs agree on it iff they are bit-identical.
  std::uint64_t hash() const;

  // The file rows are written to (empty: none).
  const std::filesystem::path& csv_file() const { return csv_file_; }
  // Flushes and closes the CSV file (no more rows may come); throws std::runtime_error naming the
  // file on a write error. Does nothing without a file or once closed.
  void close_csv();
  // Writes the kept columns as a CSV file (the same text as the streamed file); throws
  // std::logic_error unless the columns are kept.
  void write_csv(const std::filesystem::path& file) const;

 private:
  struct HashStateDeleter {
    void operator()(XXH3_state_s* s) const;
  };
  std::vector<std::string> names_;
  bool keep_columns_ = true;
  std::size_t rows_ = 0;
  std::vector<std::vector<double>> columns_;  // empty unless keep_columns_
  std::vector<ChannelStats> stats_;
  std::unique_ptr<XXH3_state_s, HashStateDeleter> hash_;
  std::filesystem::path csv_file_;
  std::FILE* csv_ = nullptr;
  std::string line_;
};

std::string hex64(std::uint64_t v);

}  // namespace farm::sim
