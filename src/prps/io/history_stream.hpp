#pragma once
// The time history streamed to disk while a run flies: rows go to DIR/history.csv.partial as
// they are recorded, flushed at least once a second, so a run killed even with SIGKILL leaves a
// readable table of what it computed; finish() renames it to history.csv atomically.
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "prps/sim/time_history.hpp"

namespace prps::io {

class HistoryStream {
 public:
  /// Opens `path` + ".partial" for writing (truncating it); throws io::OutputError naming
  /// the file and the system's reason when it cannot, before anything is computed.
  explicit HistoryStream(std::string path);
  ~HistoryStream();
  HistoryStream(const HistoryStream&) = delete;
  HistoryStream& operator=(const HistoryStream&) = delete;

  /// The header line, before the rows; called again, the file starts over with the new header
  /// (the caller then sends every row again: a staged sequence whose table gained columns).
  void columns(const std::vector<sim::Column>& columns);
  /// One row of SI values, in the columns' order (the bytes history_csv writes for it).
  void row(const double* values);
  /// Flushes, closes and renames the partial file to `path`; throws std::runtime_error on a
  /// write error (disk full), leaving the partial file.
  void finish();

  const std::string& path() const { return path_; }
  std::string partial_path() const { return path_ + ".partial"; }

 private:
  void write_buffer();

  std::string path_;
  std::FILE* file_ = nullptr;
  std::vector<double> scales_;
  std::string buffer_;
  std::chrono::steady_clock::time_point last_flush_;
  bool failed_ = false;
  bool header_written_ = false;
};

}  // namespace prps::io
