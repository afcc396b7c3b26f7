#include "prps/report/decimate.hpp"

#include <algorithm>
#include <cmath>

namespace prps::report {

std::vector<std::size_t> strided_rows(std::size_t rows, std::size_t max_rows) {
  std::vector<std::size_t> out;
  if (rows == 0) return out;
  const std::size_t stride =
      std::max<std::size_t>(1, (rows + max_rows - 1) / std::max<std::size_t>(1, max_rows));
  for (std::size_t i = 0; i < rows; i += stride) out.push_back(i);
  if (out.back() != rows - 1) out.push_back(rows - 1);
  return out;
}

std::vector<std::size_t> min_max_rows(const std::vector<double>& y, std::size_t buckets) {
  const std::size_t n = y.size();
  std::vector<std::size_t> keep;
  if (n == 0) return keep;
  // Short columns are kept whole: thinning would save nothing.
  if (n <= 2 * buckets + 2) {
    keep.resize(n);
    for (std::size_t i = 0; i < n; ++i) keep[i] = i;
    return keep;
  }
  keep.push_back(0);
  keep.push_back(n - 1);
  for (std::size_t b = 0; b < buckets; ++b) {
    const std::size_t lo = b * n / buckets, hi = (b + 1) * n / buckets;
    std::size_t imin = n, imax = n;
    for (std::size_t i = lo; i < hi; ++i) {
      if (!std::isfinite(y[i])) continue;
      if (imin == n || y[i] < y[imin]) imin = i;
      if (imax == n || y[i] > y[imax]) imax = i;
    }
    if (imin != n) keep.push_back(imin);
    if (imax != n) keep.push_back(imax);
  }
  // A body that joins or leaves: both sides of the edge, so the plot shows the gap where it is.
  for (std::size_t i = 1; i < n; ++i) {
    if (std::isfinite(y[i]) != std::isfinite(y[i - 1])) {
      keep.push_back(i - 1);
      keep.push_back(i);
    }
  }
  std::sort(keep.begin(), keep.end());
  keep.erase(std::unique(keep.begin(), keep.end()), keep.end());
  return keep;
}

}  // namespace prps::report
