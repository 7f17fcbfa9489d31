#include "analysis/PairCorrelator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace repose {

PairCorrelator::Sample PairCorrelator::Sample::quantised(std::vector<std::uint64_t> keys,
                                                         const std::vector<std::array<double, width>>& forces) {
  Sample s;
  s.key = std::move(keys);
  s.value.resize(forces.size());
  for (int part = 0; part < 2; ++part) {
    double largest = 0;
    for (const auto& f : forces)
      for (int d = 3 * part; d < 3 * part + 3; ++d) largest = std::max(largest, std::abs(f[d]));
    if (largest > 0) s.unit[part] = largest / 32767;
    for (std::size_t c = 0; c < forces.size(); ++c)
      for (int d = 3 * part; d < 3 * part + 3; ++d) s.value[c][d] = std::int16_t(std::lround(forces[c][d] / s.unit[part]));
  }
  return s;
}

double PairCorrelator::dot(const Sample& a, const Sample& b, int part) {
  std::int64_t s = 0;  // exact: at most 2^31 per product
  std::size_t i = 0, j = 0;
  while (i < a.key.size() && j < b.key.size()) {
    if (a.key[i] < b.key[j]) ++i;
    else if (b.key[j] < a.key[i]) ++j;
    else {
      for (int d = 3 * part; d < 3 * part + 3; ++d) s += std::int64_t(a.value[i][d]) * b.value[j][d];
      ++i, ++j;
    }
  }
  return double(s) * a.unit[part] * b.unit[part];
}

// The sample enters level 0; each fed level passes the list leaving its window up one level.
void PairCorrelator::push(Sample s) {
  const StoreLayout st = schedule_.layout();
  Sample carry = std::exchange(store_[at(st, 0, st.entry0())], std::move(s));
  for (int l = 1; l < st.fed; ++l) std::swap(store_[at(st, l, st.entry(l))], carry);
  const Sample& now = store_[at(st, 0, st.entry0())];
  for (const auto& [level, j] : schedule_.due(st)) {
    int l = level;
    const int slot = st.find(l, j);
    const Sample& then = store_[at(st, l, slot)];
    sums_.add(level * st.p + j, [&](int part) { return dot(now, then, part); });
  }
  schedule_.advance();
}

std::vector<long> PairCorrelator::lags() const {
  std::vector<long> out;
  const int p = schedule_.spec().points;
  for (int l = 0; l < schedule_.spec().levels; ++l)
    for (int j = schedule_.first_slot(l); j < p; ++j)
      if (sums_.count(l * p + j) > 0) out.push_back(schedule_.lag(l, j));
  return out;
}

std::vector<double> PairCorrelator::normalised(int part) const {
  std::vector<double> out;
  const int p = schedule_.spec().points;
  const double zero = sums_.count(0) > 0 ? sums_.mean(part, 0, 1) : 0.0;
  for (int l = 0; l < schedule_.spec().levels; ++l)
    for (int j = schedule_.first_slot(l); j < p; ++j)
      if (sums_.count(l * p + j) > 0) out.push_back(zero > 0 ? sums_.mean(part, l * p + j, 1) / zero : 0.0);
  return out;
}

std::vector<double> PairCorrelator::origins() const {
  std::vector<double> out;
  for (int s = 0; s < schedule_.slots(); ++s) if (sums_.count(s) > 0) out.push_back(double(sums_.count(s)));
  return out;
}

// The stored lists concatenated, with their lengths.
void PairCorrelator::save(Hdf5File& out, const std::string& g) const {
  std::vector<std::int64_t> lengths, keys, values;
  std::vector<double> units;
  for (const Sample& s : store_) {
    lengths.push_back(std::int64_t(s.key.size()));
    keys.insert(keys.end(), s.key.begin(), s.key.end());
    for (const auto& v : s.value) values.insert(values.end(), v.begin(), v.end());
    units.insert(units.end(), s.unit, s.unit + 2);
  }
  out.write(g + "/lengths", lengths, {hsize_t(lengths.size())});
  out.write(g + "/keys", keys, {hsize_t(keys.size())});
  out.write(g + "/values", values, {hsize_t(values.size() / width), hsize_t(width)});
  out.write(g + "/units", units, {hsize_t(store_.size()), 2});
  sums_.save(out, g);
  out.write(g + "/samples", std::vector<std::int64_t>{schedule_.samples()}, {1});
}

void PairCorrelator::load(const Hdf5Reader& in, const std::string& g) {
  const auto lengths = in.integers(g + "/lengths"), keys = in.integers(g + "/keys");
  const auto values = in.integers(g + "/values");
  const auto units = in.doubles(g + "/units");
  sums_.load(in, g);
  if (lengths.size() != store_.size() || values.size() != keys.size() * width || units.size() != 2 * store_.size())
    throw std::runtime_error(in.path() + ": " + g + " was written with other correlator parameters");
  std::size_t from = 0, n = 0;
  for (Sample& s : store_) {
    const std::size_t len = std::size_t(lengths[n++]);
    if (from + len > keys.size()) throw std::runtime_error(in.path() + ": " + g + " is inconsistent");
    s.key.assign(keys.begin() + from, keys.begin() + from + len);
    s.value.resize(len);
    for (std::size_t c = 0; c < len; ++c)
      for (int d = 0; d < width; ++d) s.value[c][d] = std::int16_t(values[(from + c) * width + d]);
    s.unit[0] = units[2 * (n - 1)];
    s.unit[1] = units[2 * (n - 1) + 1];
    from += len;
  }
  schedule_.restore(in.integers(g + "/samples").at(0));
}

std::size_t PairCorrelator::bytes() const {
  std::size_t b = 0;
  for (const auto& s : store_) b += s.bytes();
  return b;
}

std::size_t PairCorrelator::bytes_when_full() const {
  std::size_t held = 0;
  for (const auto& s : store_) held += !s.key.empty();
  return held ? bytes() * store_.size() / held : 0;
}

}  // namespace repose
