#pragma once
// Reading back what Hdf5File wrote (checkpoints): whole datasets as double or int64 vectors with
// their shape, and string attributes. Every failure names the file and the object.
#include <hdf5.h>

#include <cstdint>
#include <string>
#include <vector>

namespace repose {

class Hdf5Reader {
 public:
  explicit Hdf5Reader(const std::string& path);  // throws if it is not a readable HDF5 file
  ~Hdf5Reader();
  Hdf5Reader(const Hdf5Reader&) = delete;
  Hdf5Reader& operator=(const Hdf5Reader&) = delete;

  bool has(const std::string& object) const;
  std::vector<hsize_t> shape(const std::string& dataset) const;
  // frame >= 0: only that index along the first dimension (one frame of a time series).
  std::vector<double> doubles(const std::string& dataset, long frame = -1) const;
  std::vector<std::int64_t> integers(const std::string& dataset, long frame = -1) const;
  std::string attribute(const std::string& object, const std::string& name) const;
  const std::string& path() const { return path_; }
  // Recomputes Hdf5File::content_hash() over every dataset of the file.
  std::uint64_t content_hash() const;

 private:
  template <class T> std::vector<T> read(const std::string& dataset, hid_t type, long frame) const;
  std::string path_;
  hid_t file_ = -1;
};

}  // namespace repose
