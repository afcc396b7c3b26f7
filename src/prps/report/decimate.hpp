#pragma once
// Thinning a time history for the page: evenly strided rows for the replay frames (positions
// stay exact values of history.csv), and per-column min/max-preserving rows for the plots, so
// a peak is never lost however far a long run is thinned.
#include <cstddef>
#include <vector>

namespace prps::report {

/// Rows 0, s, 2s, ... and the last row, with the smallest stride s that keeps at most
/// `max_rows` (plus the last); every row when there are no more than `max_rows`.
std::vector<std::size_t> strided_rows(std::size_t rows, std::size_t max_rows);

/// The rows that keep the shape of `y` in `buckets` equal slices of rows: in each slice the
/// rows of its smallest and largest finite value, the first and last row overall, and the rows
/// on both sides of every change between finite and NaN (the edges of a gap). Ascending.
std::vector<std::size_t> min_max_rows(const std::vector<double>& y, std::size_t buckets);

}  // namespace prps::report
