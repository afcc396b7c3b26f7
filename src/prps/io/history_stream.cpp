#include "prps/io/history_stream.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>

#include "prps/io/output_files.hpp"

namespace prps::io {

namespace {

// Rows are formatted into a buffer and written in blocks of this size, or at least once a
// second of wall time, whichever comes first: a kill loses at most a second of rows.
constexpr std::size_t kBlockBytes = std::size_t{1} << 16;
constexpr std::chrono::seconds kFlushInterval{1};

}  // namespace

HistoryStream::HistoryStream(std::string path)
    : path_(std::move(path)), last_flush_(std::chrono::steady_clock::now()) {
  file_ = std::fopen(partial_path().c_str(), "wb");
  if (!file_) {
    throw OutputError(fmt::format("cannot write '{}': {}", partial_path(), std::strerror(errno)));
  }
  buffer_.reserve(kBlockBytes * 2);
}

HistoryStream::~HistoryStream() {
  // Unfinished (an exception, an error): keep what was computed in the partial file.
  if (file_) {
    write_buffer();
    std::fclose(file_);
  }
}

void HistoryStream::columns(const std::vector<sim::Column>& columns) {
  if (header_written_) {
    // The table's columns grew (a staged sequence's canopy joined): start the file again, the
    // caller sends every row so far under the new header.
    buffer_.clear();
    std::fclose(file_);
    file_ = std::fopen(partial_path().c_str(), "wb");
    if (!file_) {
      failed_ = true;
      return;
    }
  }
  header_written_ = true;
  scales_ = output_column_scales(columns);
  buffer_ += history_csv_header(columns);
  write_buffer();
}

void HistoryStream::row(const double* values) {
  append_history_csv_row(buffer_, values, scales_);
  const auto now = std::chrono::steady_clock::now();
  if (buffer_.size() >= kBlockBytes || now - last_flush_ >= kFlushInterval) {
    write_buffer();
    last_flush_ = now;
  }
}

void HistoryStream::write_buffer() {
  if (!file_ || buffer_.empty()) return;
  if (std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size() ||
      std::fflush(file_) != 0) {
    failed_ = true;
  }
  buffer_.clear();
}

void HistoryStream::finish() {
  write_buffer();
  const bool closed = file_ && std::fclose(file_) == 0;
  file_ = nullptr;
  if (failed_ || !closed) {
    throw std::runtime_error(
        fmt::format("failed writing '{}' (disk full?); the rows written so far are kept there",
                    partial_path()));
  }
  std::error_code ec;
  std::filesystem::rename(partial_path(), path_, ec);
  if (ec) {
    throw std::runtime_error(
        fmt::format("cannot rename '{}' to '{}': {}", partial_path(), path_, ec.message()));
  }
}

}  // namespace prps::io
