#include "analysis/PairCorrelator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace repose {

PairCorrelator::Sample PairCorrelator::Sample::quantised(std::vector<std::uint64_t> keys,
                                                         const std::vector<std::array<double, width>>& forces,
                                                         const RankGroup& ranks) {
  Sample s;
  s.key = std::move(keys);
  s.value.resize(forces.size());
  for (int part = 0; part < 2; ++part) {
    double largest = 0;
    for (const auto& f : forces)
      for (int d = 3 * part; d < 3 * part + 3; ++d) largest = std::max(largest, std::abs(f[d]));
    largest = max_over(largest, ranks);
    if (largest > 0) s.unit[part] = largest / 32767;
    for (std::size_t c = 0; c < forces.size(); ++c)
      for (int d = 3 * part; d < 3 * part + 3; ++d) s.value[c][d] = std::int16_t(std::lround(forces[c][d] / s.unit[part]));
  }
  return s;
}

bool PairCorrelator::keeps(std::uint64_t key, int thin) {
  key = (key ^ (key >> 30)) * 0xbf58476d1ce4e5b9ull;  // splitmix64's finaliser: neighbouring keys scatter
  key = (key ^ (key >> 27)) * 0x94d049bb133111ebull;
  return (key ^ (key >> 31)) % std::uint64_t(thin) == 0;
}

std::int64_t PairCorrelator::dot(const Sample& a, const Sample& b, int part, int thin) {
  std::int64_t s = 0;  // exact: at most 2^31 per product
  std::size_t i = 0, j = 0;
  while (i < a.key.size() && j < b.key.size()) {
    if (a.key[i] < b.key[j]) ++i;
    else if (b.key[j] < a.key[i]) ++j;
    else {
      if (thin == 1 || keeps(a.key[i], thin))
        for (int d = 3 * part; d < 3 * part + 3; ++d) s += std::int64_t(a.value[i][d]) * b.value[j][d];
      ++i, ++j;
    }
  }
  return s;
}

PairCorrelator::Sample PairCorrelator::thinned(Sample s, int thin) {
  std::size_t n = 0;
  for (std::size_t c = 0; c < s.key.size(); ++c)
    if (keeps(s.key[c], thin)) { s.key[n] = s.key[c]; s.value[n++] = s.value[c]; }
  s.key.resize(n);
  s.value.resize(n);
  s.key.shrink_to_fit();
  s.value.shrink_to_fit();
  return s;
}

bool PairCorrelator::thinned_slot(std::size_t k) const {
  const auto& spec = schedule_.spec();
  return k >= std::size_t(spec.points + (spec.first_thinned() - 1) * (spec.points - spec.points / spec.combine));
}

// The sample enters level 0; each fed level passes the list leaving its window up one level.
void PairCorrelator::push(Sample s) {
  const StoreLayout st = schedule_.layout();
  const MultipleTauSpec& spec = schedule_.spec();
  Sample carry = std::exchange(store_[at(st, 0, st.entry0())], std::move(s));
  for (int l = 1; l < st.fed; ++l) {
    if (l == spec.first_thinned()) carry = thinned(std::move(carry), spec.thin);
    std::swap(store_[at(st, l, st.entry(l))], carry);
  }
  const Sample& now = store_[at(st, 0, st.entry0())];
  const auto then = [&](int level, int j) -> const Sample& {  // V_level[newest - j]
    const int slot = st.find(level, j);  // (moves to the level that holds it)
    return store_[at(st, level, slot)];
  };
  const auto due = schedule_.due(st);
  std::vector<std::int64_t> dots;  // (lag due, part), then lag 0 of the kept pairs; summed exactly over the ranks
  for (const auto& [l, j] : due)
    for (int part = 0; part < 2; ++part) dots.push_back(dot(now, then(l, j), part));
  const bool thins = spec.first_thinned() < spec.levels;
  for (int part = 0; part < 2; ++part) dots.push_back(thins ? dot(now, now, part, spec.thin) : 0);
  sum_over(dots, share_.ranks);
  const std::size_t kept = 2 * due.size();
  for (std::size_t k = 0; k < due.size(); ++k) {
    const auto [l, j] = due[k];
    const Sample& old = then(l, j);
    sums_.add(l * st.p + j, [&](int part) {
      const double scale = now.unit[part % 2] * old.unit[part % 2];
      if (part < 2) return double(dots[2 * k + part]) * scale;
      return l == 0 && j == 0 ? double(dots[kept + part - 2]) * scale : 0.0;
    });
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
  const auto zero = [&](int l) {  // F(0) of the pairs level l correlates
    const int of = schedule_.spec().thinned(l) ? part + 2 : part;
    return sums_.count(0) > 0 ? sums_.mean(of, 0, 1) : 0.0;
  };
  for (int l = 0; l < schedule_.spec().levels; ++l)
    for (int j = schedule_.first_slot(l); j < p; ++j)
      if (sums_.count(l * p + j) > 0) out.push_back(zero(l) > 0 ? sums_.mean(part, l * p + j, 1) / zero(l) : 0.0);
  return out;
}

std::vector<double> PairCorrelator::origins() const {
  std::vector<double> out;
  for (int s = 0; s < schedule_.slots(); ++s) if (sums_.count(s) > 0) out.push_back(double(sums_.count(s)));
  return out;
}

// Every rank's lists, flattened (lengths, keys, values), onto rank 0: there list k is every
// rank's list k concatenated in rank order, i.e. in key order.
void PairCorrelator::collect() {
  if (share_.ranks.size == 1) return;
  std::vector<std::int64_t> lengths;
  std::vector<std::uint64_t> keys;
  std::vector<std::array<std::int16_t, width>> values;
  for (const Sample& s : store_) {
    lengths.push_back(std::int64_t(s.key.size()));
    keys.insert(keys.end(), s.key.begin(), s.key.end());
    values.insert(values.end(), s.value.begin(), s.value.end());
  }
  const auto all_lengths = gather_to_root(lengths, share_.ranks);
  const auto all_keys = gather_to_root(keys, share_.ranks);
  const auto all_values = gather_to_root(values, share_.ranks);
  if (share_.ranks.rank != 0) return;
  whole_.assign(store_.size(), Sample{});
  std::size_t from = 0, n = 0;
  for (int r = 0; r < share_.ranks.size; ++r)
    for (Sample& w : whole_) {
      const auto len = std::ptrdiff_t(all_lengths[n++]);
      w.key.insert(w.key.end(), all_keys.begin() + std::ptrdiff_t(from), all_keys.begin() + std::ptrdiff_t(from) + len);
      w.value.insert(w.value.end(), all_values.begin() + std::ptrdiff_t(from), all_values.begin() + std::ptrdiff_t(from) + len);
      from += std::size_t(len);
    }
  for (std::size_t k = 0; k < store_.size(); ++k) std::copy(store_[k].unit, store_[k].unit + 2, whole_[k].unit);
}

// The stored lists (of every rank) concatenated, with their lengths.
void PairCorrelator::save(Hdf5File& out, const std::string& g) const {
  std::vector<std::int64_t> lengths, keys, values;
  std::vector<double> units;
  for (const Sample& s : share_.ranks.size > 1 ? whole_ : store_) {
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
  whole_.clear();  // released once written
}

// Every rank keeps the contacts of its share (a checkpoint written on any number of ranks).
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
    s.key.clear();
    s.value.clear();
    for (std::size_t c = from; c < from + len; ++c) {
      if (!share_.owns(std::int64_t(std::uint64_t(keys[c]) >> 32))) continue;
      s.key.push_back(std::uint64_t(keys[c]));
      std::array<std::int16_t, width> v;
      for (int d = 0; d < width; ++d) v[std::size_t(d)] = std::int16_t(values[c * width + std::size_t(d)]);
      s.value.push_back(v);
    }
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

// Full and thinned lists projected apart (before any thinned list is held, as 1/thin of a full one).
std::size_t PairCorrelator::bytes_when_full() const {
  std::size_t held[2] = {0, 0}, bytes[2] = {0, 0}, slots[2] = {0, 0};
  for (std::size_t k = 0; k < store_.size(); ++k) {
    const int t = thinned_slot(k);
    ++slots[t];
    if (!store_[k].key.empty()) { ++held[t]; bytes[t] += store_[k].bytes(); }
  }
  if (held[0] == 0) return 0;
  const double full = double(bytes[0]) / held[0];
  const double thin = held[1] ? double(bytes[1]) / held[1] : full / schedule_.spec().thin;
  return std::size_t(full * slots[0] + thin * slots[1]);
}

}  // namespace repose
