#include "core/Hdf5Reader.hpp"

#include <stdexcept>

#include "core/Hdf5File.hpp"

namespace repose {

Hdf5Reader::Hdf5Reader(const std::string& path) : path_(path) {
  H5E_BEGIN_TRY { file_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT); } H5E_END_TRY;
  if (file_ < 0) throw std::runtime_error(path + ": not a readable HDF5 file (missing, truncated or corrupt)");
}

Hdf5Reader::~Hdf5Reader() {
  if (file_ >= 0) H5Fclose(file_);
}

bool Hdf5Reader::has(const std::string& object) const {
  // Checks each component, as H5Lexists requires the parents to exist.
  for (std::size_t slash = object.find('/', 1);; slash = object.find('/', slash + 1)) {
    const std::string part = object.substr(0, slash);
    htri_t e;
    H5E_BEGIN_TRY { e = H5Lexists(file_, part.c_str(), H5P_DEFAULT); } H5E_END_TRY;
    if (e <= 0) return false;
    if (slash == std::string::npos) return true;
  }
}

std::vector<hsize_t> Hdf5Reader::shape(const std::string& dataset) const {
  if (!has(dataset)) throw std::runtime_error(path_ + ": missing dataset " + dataset);
  const hid_t d = H5Dopen2(file_, dataset.c_str(), H5P_DEFAULT);
  const hid_t space = H5Dget_space(d);
  std::vector<hsize_t> dims(std::max(0, H5Sget_simple_extent_ndims(space)));
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  H5Sclose(space);
  H5Dclose(d);
  return dims;
}

template <class T>
std::vector<T> Hdf5Reader::read(const std::string& dataset, hid_t type, long frame) const {
  // A corrupt header may claim any shape: refuse one whose values the file's bytes cannot hold
  // (Repose writes uncompressed 8-byte values) before allocating for it.
  hsize_t file_bytes = 0;
  H5Fget_filesize(file_, &file_bytes);
  const hsize_t limit = file_bytes / sizeof(T);
  std::vector<hsize_t> dims = shape(dataset);
  if (frame >= 0 && (dims.empty() || hsize_t(frame) >= dims[0]))
    throw std::runtime_error(path_ + ": dataset " + dataset + " has no frame " + std::to_string(frame));
  std::vector<hsize_t> start(dims.size(), 0), count = dims;
  if (frame >= 0) { start[0] = hsize_t(frame); count[0] = 1; }
  std::size_t n = 1;
  for (hsize_t d : count) {
    if (d != 0 && n > limit / d)
      throw std::runtime_error(path_ + ": dataset " + dataset + " claims more values than the file's " + std::to_string(file_bytes) +
                               " bytes can hold (corrupt file?)");
    n *= d;
  }
  std::vector<T> out(n);
  const hid_t d = H5Dopen2(file_, dataset.c_str(), H5P_DEFAULT);
  hid_t fspace = H5S_ALL, mspace = H5S_ALL;
  if (frame >= 0) {
    fspace = H5Dget_space(d);
    H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
    const hsize_t flat = n;
    mspace = H5Screate_simple(1, &flat, nullptr);
  }
  herr_t status;
  H5E_BEGIN_TRY { status = n ? H5Dread(d, type, mspace, fspace, H5P_DEFAULT, out.data()) : 0; } H5E_END_TRY;
  if (frame >= 0) { H5Sclose(mspace); H5Sclose(fspace); }
  H5Dclose(d);
  if (status < 0) throw std::runtime_error(path_ + ": cannot read dataset " + dataset + " (corrupt file?)");
  return out;
}

std::vector<double> Hdf5Reader::doubles(const std::string& dataset, long frame) const {
  return read<double>(dataset, H5T_NATIVE_DOUBLE, frame);
}
std::vector<std::int64_t> Hdf5Reader::integers(const std::string& dataset, long frame) const {
  return read<std::int64_t>(dataset, H5T_NATIVE_INT64, frame);
}

std::string Hdf5Reader::attribute(const std::string& object, const std::string& name) const {
  hid_t a;
  H5E_BEGIN_TRY { a = H5Aopen_by_name(file_, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT); } H5E_END_TRY;
  if (a < 0) throw std::runtime_error(path_ + ": missing attribute " + object + "@" + name);
  const hid_t type = H5Aget_type(a);
  const std::size_t size = H5Tget_size(type);
  std::string value(size, '\0');
  const hid_t mem = H5Tcopy(H5T_C_S1);
  H5Tset_size(mem, size);
  const herr_t status = H5Aread(a, mem, value.data());
  H5Tclose(mem);
  H5Tclose(type);
  H5Aclose(a);
  if (status < 0) throw std::runtime_error(path_ + ": cannot read attribute " + object + "@" + name);
  value.resize(value.find('\0') == std::string::npos ? value.size() : value.find('\0'));
  return value;
}

std::uint64_t Hdf5Reader::content_hash() const {
  struct Visit { const Hdf5Reader* self; std::uint64_t hash = 0; bool failed = false; std::string why; } v{this};
  auto cb = [](hid_t, const char* name, const H5L_info_t*, void* data) -> herr_t {
    auto& v = *static_cast<Visit*>(data);
    const hid_t o = H5Oopen(v.self->file_, name, H5P_DEFAULT);
    if (o < 0) { v.failed = true; return -1; }
    const bool dataset = H5Iget_type(o) == H5I_DATASET;
    H5Oclose(o);
    if (!dataset) return 0;
    try {
      const hid_t d = H5Dopen2(v.self->file_, name, H5P_DEFAULT);
      const hid_t t = H5Dget_type(d);
      const bool integer = H5Tget_class(t) == H5T_INTEGER;
      H5Tclose(t);
      H5Dclose(d);
      if (integer) {
        const auto x = v.self->integers(name);
        v.hash += dataset_hash(name, x.data(), x.size() * sizeof(std::int64_t));
      } else {
        const auto x = v.self->doubles(name);
        v.hash += dataset_hash(name, x.data(), x.size() * sizeof(double));
      }
    } catch (const std::runtime_error& e) {  // Hdf5Reader's own errors name the file and the dataset
      v.failed = true;
      v.why = e.what();
      return -1;
    } catch (...) {
      v.failed = true;
      return -1;
    }
    return 0;
  };
  herr_t status;
  H5E_BEGIN_TRY { status = H5Lvisit(file_, H5_INDEX_NAME, H5_ITER_NATIVE, cb, &v); } H5E_END_TRY;
  if (!v.why.empty()) throw std::runtime_error(v.why);
  if (status < 0 || v.failed) throw std::runtime_error(path_ + ": cannot read every dataset (corrupt file?)");
  return v.hash;
}

}  // namespace repose
