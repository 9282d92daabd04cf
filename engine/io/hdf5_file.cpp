#include "engine/io/hdf5_file.h"

#include <filesystem>
#include <stdexcept>

namespace shatter {

namespace {
void check(herr_t e, const std::string& what) {
  if (e < 0) throw std::runtime_error("HDF5: " + what);
}
hid_t checked(hid_t id, const std::string& what) {
  if (id < 0) throw std::runtime_error("HDF5: " + what);
  return id;
}
H5Handle lcpl() {
  hid_t p = checked(H5Pcreate(H5P_LINK_CREATE), "property list");
  H5Pset_create_intermediate_group(p, 1);
  return H5Handle(p, H5Pclose);
}
void write_dataset(hid_t file, const std::string& path, hid_t mem_type, hid_t file_type, const void* data,
                   const std::vector<hsize_t>& dims, const std::string& units) {
  H5Handle space(checked(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), "dataspace " + path),
                 H5Sclose);
  H5Handle p = lcpl();
  H5Handle ds(checked(H5Dcreate2(file, path.c_str(), file_type, space.get(), p.get(), H5P_DEFAULT, H5P_DEFAULT),
                      "create " + path),
              H5Dclose);
  hsize_t total = 1;
  for (auto d : dims) total *= d;
  if (total > 0) check(H5Dwrite(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "write " + path);
  H5Handle t(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(t.get(), units.size() + 1);
  H5Handle as(H5Screate(H5S_SCALAR), H5Sclose);
  H5Handle a(checked(H5Acreate2(ds.get(), "units", t.get(), as.get(), H5P_DEFAULT, H5P_DEFAULT), "units " + path),
             H5Aclose);
  check(H5Awrite(a.get(), t.get(), units.c_str()), "units " + path);
}
}  // namespace

H5Handle& H5Handle::operator=(H5Handle&& o) noexcept {
  if (this != &o) {
    reset();
    id_ = o.id_;
    close_ = o.close_;
    o.id_ = -1;
  }
  return *this;
}

void H5Handle::reset() {
  if (id_ >= 0 && close_) close_(id_);
  id_ = -1;
}

H5File H5File::create(const std::string& path) {
  H5File f;
  f.file_ = H5Handle(checked(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), "create " + path),
                     H5Fclose);
  return f;
}

H5File H5File::open_read(const std::string& path) {
  // A missing file is an ordinary user error: say so without HDF5's error stack.
  if (!std::filesystem::exists(path)) throw std::runtime_error("no such file: " + path);
  H5File f;
  f.file_ = H5Handle(checked(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), "open " + path), H5Fclose);
  return f;
}

H5File H5File::open_rw(const std::string& path) {
  // A missing file is an ordinary user error: say so without HDF5's error stack.
  if (!std::filesystem::exists(path)) throw std::runtime_error("no such file: " + path);
  H5File f;
  f.file_ = H5Handle(checked(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), "open " + path), H5Fclose);
  return f;
}

void H5File::truncate(const std::string& path, hsize_t n) const {
  H5Handle ds(checked(H5Dopen2(id(), path.c_str(), H5P_DEFAULT), "open " + path), H5Dclose);
  check(H5Dset_extent(ds.get(), &n), "truncate " + path);
}

void H5File::remove(const std::string& path) const { check(H5Ldelete(id(), path.c_str(), H5P_DEFAULT), "remove " + path); }

void H5File::flush() const { check(H5Fflush(id(), H5F_SCOPE_GLOBAL), "flush"); }

void H5File::write(const std::string& path, const std::vector<double>& v, const std::vector<hsize_t>& dims,
                   const std::string& units) const {
  write_dataset(id(), path, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, v.data(), dims, units);
}

void H5File::write(const std::string& path, const std::vector<uint32_t>& v, const std::vector<hsize_t>& dims,
                   const std::string& units) const {
  write_dataset(id(), path, H5T_NATIVE_UINT32, H5T_STD_U32LE, v.data(), dims, units);
}

void H5File::write_string(const std::string& path, const std::string& text, const std::string& units) const {
  H5Handle t(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(t.get(), text.size() + 1);
  H5Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  H5Handle p = lcpl();
  H5Handle ds(checked(H5Dcreate2(id(), path.c_str(), t.get(), space.get(), p.get(), H5P_DEFAULT, H5P_DEFAULT),
                      "create " + path),
              H5Dclose);
  check(H5Dwrite(ds.get(), t.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, text.c_str()), "write " + path);
  attr(path, "units", units);
}

void H5File::group(const std::string& path) const {
  if (exists(path)) return;
  H5Handle p = lcpl();
  H5Handle g(checked(H5Gcreate2(id(), path.c_str(), p.get(), H5P_DEFAULT, H5P_DEFAULT), "group " + path), H5Gclose);
}

namespace {
// Attributes are overwritten: a resumed run updates those of the run it continues.
void drop_attr(hid_t file, const std::string& object, const std::string& name) {
  if (H5Aexists_by_name(file, object.c_str(), name.c_str(), H5P_DEFAULT) > 0)
    H5Adelete_by_name(file, object.c_str(), name.c_str(), H5P_DEFAULT);
}
}  // namespace

void H5File::attr(const std::string& object, const std::string& name, const std::string& value) const {
  drop_attr(id(), object, name);
  H5Handle t(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(t.get(), value.size() + 1);
  H5Handle s(H5Screate(H5S_SCALAR), H5Sclose);
  H5Handle a(checked(H5Acreate_by_name(id(), object.c_str(), name.c_str(), t.get(), s.get(), H5P_DEFAULT,
                                       H5P_DEFAULT, H5P_DEFAULT),
                     "attribute " + name),
             H5Aclose);
  check(H5Awrite(a.get(), t.get(), value.c_str()), "attribute " + name);
}

void H5File::attr(const std::string& object, const std::string& name, double value) const {
  drop_attr(id(), object, name);
  H5Handle s(H5Screate(H5S_SCALAR), H5Sclose);
  H5Handle a(checked(H5Acreate_by_name(id(), object.c_str(), name.c_str(), H5T_IEEE_F64LE, s.get(), H5P_DEFAULT,
                                       H5P_DEFAULT, H5P_DEFAULT),
                     "attribute " + name),
             H5Aclose);
  check(H5Awrite(a.get(), H5T_NATIVE_DOUBLE, &value), "attribute " + name);
}

void H5File::attr(const std::string& object, const std::string& name, int64_t value) const {
  drop_attr(id(), object, name);
  H5Handle s(H5Screate(H5S_SCALAR), H5Sclose);
  H5Handle a(checked(H5Acreate_by_name(id(), object.c_str(), name.c_str(), H5T_STD_I64LE, s.get(), H5P_DEFAULT,
                                       H5P_DEFAULT, H5P_DEFAULT),
                     "attribute " + name),
             H5Aclose);
  check(H5Awrite(a.get(), H5T_NATIVE_INT64, &value), "attribute " + name);
}

void H5File::create_series(const std::string& path, const std::string& units, hsize_t chunk, bool integer) const {
  hsize_t dims = 0, maxdims = H5S_UNLIMITED;
  H5Handle space(H5Screate_simple(1, &dims, &maxdims), H5Sclose);
  H5Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  H5Pset_chunk(dcpl.get(), 1, &chunk);
  H5Handle p = lcpl();
  H5Handle ds(checked(H5Dcreate2(id(), path.c_str(), integer ? H5T_STD_U32LE : H5T_IEEE_F64LE, space.get(), p.get(),
                                 dcpl.get(), H5P_DEFAULT),
                      "create " + path),
              H5Dclose);
  attr(path, "units", units);
}

namespace {
void append_typed(hid_t file, const std::string& path, hid_t mem_type, const void* data, hsize_t count) {
  if (count == 0) return;
  H5Handle ds(checked(H5Dopen2(file, path.c_str(), H5P_DEFAULT), "open " + path), H5Dclose);
  H5Handle old(H5Dget_space(ds.get()), H5Sclose);
  hsize_t n = 0;
  H5Sget_simple_extent_dims(old.get(), &n, nullptr);
  hsize_t total = n + count;
  check(H5Dset_extent(ds.get(), &total), "extend " + path);
  H5Handle fs(H5Dget_space(ds.get()), H5Sclose);
  H5Sselect_hyperslab(fs.get(), H5S_SELECT_SET, &n, nullptr, &count, nullptr);
  H5Handle ms(H5Screate_simple(1, &count, nullptr), H5Sclose);
  check(H5Dwrite(ds.get(), mem_type, ms.get(), fs.get(), H5P_DEFAULT, data), "append " + path);
}
}  // namespace

void H5File::append(const std::string& path, const double* data, hsize_t count) const {
  append_typed(id(), path, H5T_NATIVE_DOUBLE, data, count);
}

void H5File::append(const std::string& path, const uint32_t* data, hsize_t count) const {
  append_typed(id(), path, H5T_NATIVE_UINT32, data, count);
}

bool H5File::exists(const std::string& path) const {
  // Check each component, since H5Lexists fails on a missing intermediate group.
  std::string cur;
  std::size_t pos = 1;
  while (pos <= path.size()) {
    std::size_t next = path.find('/', pos);
    if (next == std::string::npos) next = path.size();
    cur = path.substr(0, next);
    if (H5Lexists(id(), cur.c_str(), H5P_DEFAULT) <= 0) return false;
    pos = next + 1;
  }
  return true;
}

std::vector<hsize_t> H5File::shape(const std::string& path) const {
  H5Handle ds(checked(H5Dopen2(id(), path.c_str(), H5P_DEFAULT), "open " + path), H5Dclose);
  H5Handle s(H5Dget_space(ds.get()), H5Sclose);
  int rank = H5Sget_simple_extent_ndims(s.get());
  std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(rank, 0)));
  if (rank > 0) H5Sget_simple_extent_dims(s.get(), dims.data(), nullptr);
  return dims;
}

std::vector<double> H5File::read_doubles(const std::string& path) const {
  H5Handle ds(checked(H5Dopen2(id(), path.c_str(), H5P_DEFAULT), "open " + path), H5Dclose);
  H5Handle s(H5Dget_space(ds.get()), H5Sclose);
  std::vector<double> v(static_cast<std::size_t>(H5Sget_simple_extent_npoints(s.get())));
  if (!v.empty()) check(H5Dread(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), "read " + path);
  return v;
}

std::string H5File::read_attr_string(const std::string& object, const std::string& name) const {
  H5Handle a(checked(H5Aopen_by_name(id(), object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT),
                     "attribute " + object + "@" + name),
             H5Aclose);
  H5Handle t(H5Aget_type(a.get()), H5Tclose);
  if (H5Tget_class(t.get()) != H5T_STRING) return {};
  std::string s(H5Tget_size(t.get()), '\0');
  check(H5Aread(a.get(), t.get(), s.data()), "read attribute " + name);
  return std::string(s.c_str());
}

double H5File::read_attr_double(const std::string& object, const std::string& name) const {
  H5Handle a(checked(H5Aopen_by_name(id(), object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT),
                     "attribute " + object + "@" + name),
             H5Aclose);
  double v = 0;
  check(H5Aread(a.get(), H5T_NATIVE_DOUBLE, &v), "read attribute " + name);
  return v;
}

bool H5File::has_attr(const std::string& object, const std::string& name) const {
  return exists(object) && H5Aexists_by_name(id(), object.c_str(), name.c_str(), H5P_DEFAULT) > 0;
}

std::string H5File::read_string(const std::string& path) const {
  H5Handle ds(checked(H5Dopen2(id(), path.c_str(), H5P_DEFAULT), "open " + path), H5Dclose);
  H5Handle t(H5Dget_type(ds.get()), H5Tclose);
  std::string s(H5Tget_size(t.get()), '\0');
  check(H5Dread(ds.get(), t.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, s.data()), "read " + path);
  return std::string(s.c_str());
}

namespace {
herr_t collect(hid_t, const char* name, const H5O_info_t* info, void* data) {
  if (info->type == H5O_TYPE_DATASET) static_cast<std::vector<std::string>*>(data)->push_back(std::string("/") + name);
  return 0;
}
}  // namespace

std::vector<std::string> list_datasets(const H5File& f) {
  std::vector<std::string> out;
  check(H5Ovisit2(f.id(), H5_INDEX_NAME, H5_ITER_INC, collect, &out, H5O_INFO_BASIC), "visit");
  return out;
}

std::vector<unsigned char> read_raw(const H5File& f, const std::string& path) {
  H5Handle ds(checked(H5Dopen2(f.id(), path.c_str(), H5P_DEFAULT), "open " + path), H5Dclose);
  H5Handle t(H5Dget_type(ds.get()), H5Tclose);
  H5Handle s(H5Dget_space(ds.get()), H5Sclose);
  const std::size_t n = static_cast<std::size_t>(H5Sget_simple_extent_npoints(s.get())) * H5Tget_size(t.get());
  std::vector<unsigned char> v(n);
  if (n) check(H5Dread(ds.get(), t.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), "read " + path);
  return v;
}

}  // namespace shatter
