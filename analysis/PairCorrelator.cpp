#include "analysis/PairCorrelator.hpp"

#include <stdexcept>
#include <utility>

namespace repose {

double PairCorrelator::dot(const Sample& a, const Sample& b, int part) {
  double s = 0;
  std::size_t i = 0, j = 0;
  while (i < a.key.size() && j < b.key.size()) {
    if (a.key[i] < b.key[j]) ++i;
    else if (b.key[j] < a.key[i]) ++j;
    else {
      for (int d = 0; d < 3; ++d) s += double(a.value[i][3 * part + d]) * b.value[j][3 * part + d];
      ++i, ++j;
    }
  }
  return s;
}

void PairCorrelator::accumulate(Sample& into, const Sample& add) {
  Sample out;
  out.key.reserve(into.key.size() + add.key.size());
  out.value.reserve(into.key.size() + add.key.size());
  std::size_t i = 0, j = 0;
  while (i < into.key.size() || j < add.key.size()) {
    const bool take_i = j == add.key.size() || (i < into.key.size() && into.key[i] <= add.key[j]);
    const bool take_j = i == into.key.size() || (j < add.key.size() && add.key[j] <= into.key[i]);
    std::array<float, width> v{};
    if (take_i) for (int d = 0; d < width; ++d) v[d] += into.value[i][d];
    if (take_j) for (int d = 0; d < width; ++d) v[d] += add.value[j][d];
    out.key.push_back(take_i ? into.key[i] : add.key[j]);
    out.value.push_back(v);
    i += take_i;
    j += take_j;
  }
  into = std::move(out);
}

void PairCorrelator::push(Sample s) {
  const int fed = schedule_.levels_fed(), p = schedule_.spec().points, m = schedule_.spec().combine;
  for (int l = 0; l < fed; ++l) {
    const long k = schedule_.count_after(l) - 1;
    Sample next;
    if (schedule_.spec().average) {
      if (k % m == 0) pending_[l] = Sample();
      accumulate(pending_[l], s);
      if (l + 1 < fed) {
        next = pending_[l];
        for (auto& v : next.value) for (float& x : v) x /= float(m);
      }
    } else {
      if (k % m == 0) pending_[l] = s;
      if (l + 1 < fed) next = pending_[l];
    }
    ring_[std::size_t(l) * p + schedule_.ring(k)] = std::move(s);
    s = std::move(next);
  }
  for (const LagTask& t : schedule_.tasks(fed)) {
    const Sample& now = ring_[std::size_t(t.level) * p + t.now];
    const Sample& then = ring_[std::size_t(t.level) * p + t.then];
    sums_.add(t.level * p + t.slot, [&](int part) { return dot(now, then, part); });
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

// The stored samples (ring, then pending) concatenated, with their lengths.
void PairCorrelator::save(Hdf5File& out, const std::string& g) const {
  std::vector<std::int64_t> lengths, keys;
  std::vector<double> values;
  for (const auto* set : {&ring_, &pending_})
    for (const Sample& s : *set) {
      lengths.push_back(std::int64_t(s.key.size()));
      keys.insert(keys.end(), s.key.begin(), s.key.end());
      for (const auto& v : s.value) values.insert(values.end(), v.begin(), v.end());
    }
  out.write(g + "/lengths", lengths, {hsize_t(lengths.size())});
  out.write(g + "/keys", keys, {hsize_t(keys.size())});
  out.write(g + "/values", values, {hsize_t(values.size() / width), hsize_t(width)});
  sums_.save(out, g);
  out.write(g + "/samples", std::vector<std::int64_t>{schedule_.samples()}, {1});
}

void PairCorrelator::load(const Hdf5Reader& in, const std::string& g) {
  const auto lengths = in.integers(g + "/lengths"), keys = in.integers(g + "/keys");
  const auto values = in.doubles(g + "/values");
  sums_.load(in, g);
  if (lengths.size() != ring_.size() + pending_.size() || values.size() != keys.size() * width)
    throw std::runtime_error(in.path() + ": " + g + " was written with other correlator parameters");
  std::size_t at = 0, n = 0;
  for (auto* set : {&ring_, &pending_})
    for (Sample& s : *set) {
      const std::size_t len = std::size_t(lengths[n++]);
      if (at + len > keys.size()) throw std::runtime_error(in.path() + ": " + g + " is inconsistent");
      s.key.assign(keys.begin() + at, keys.begin() + at + len);
      s.value.resize(len);
      for (std::size_t c = 0; c < len; ++c)
        for (int d = 0; d < width; ++d) s.value[c][d] = float(values[(at + c) * width + d]);
      at += len;
    }
  schedule_.restore(in.integers(g + "/samples").at(0));
}

std::size_t PairCorrelator::bytes() const {
  std::size_t b = 0;
  for (const auto& s : ring_) b += s.bytes();
  for (const auto& s : pending_) b += s.bytes();
  return b;
}

}  // namespace repose
