#pragma once
// A small RAII layer over the HDF5 C API (HighFive and h5cpp are not packaged).
// HDF5 is called from one thread only. Every dataset written here carries `units`.
#include <hdf5.h>

#include <cstdint>
#include <string>
#include <vector>

namespace shatter {

class H5Handle {
 public:
  H5Handle() = default;
  H5Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  H5Handle(H5Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  H5Handle& operator=(H5Handle&& o) noexcept;
  H5Handle(const H5Handle&) = delete;
  H5Handle& operator=(const H5Handle&) = delete;
  ~H5Handle() { reset(); }
  void reset();
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }

 private:
  hid_t id_ = -1;
  herr_t (*close_)(hid_t) = nullptr;
};

class H5File {
 public:
  static H5File create(const std::string& path);     // truncates
  static H5File open_read(const std::string& path);
  static H5File open_rw(const std::string& path);
  // Shrink an extendable 1D dataset to n entries; remove a link (group or dataset).
  void truncate(const std::string& path, hsize_t n) const;
  void remove(const std::string& path) const;
  hid_t id() const { return file_.get(); }
  void flush() const;

  // Datasets at absolute paths; intermediate groups are created.
  void write(const std::string& path, const std::vector<double>& v, const std::vector<hsize_t>& dims,
             const std::string& units) const;
  void write(const std::string& path, const std::vector<uint32_t>& v, const std::vector<hsize_t>& dims,
             const std::string& units) const;
  void write_string(const std::string& path, const std::string& text, const std::string& units) const;
  void group(const std::string& path) const;
  // Attributes on an existing object (group or dataset).
  void attr(const std::string& object, const std::string& name, const std::string& value) const;
  void attr(const std::string& object, const std::string& name, double value) const;
  void attr(const std::string& object, const std::string& name, int64_t value) const;

  // An extendable 1D double dataset (chunked), then appends to it.
  void create_series(const std::string& path, const std::string& units, hsize_t chunk, bool integer = false) const;
  void append(const std::string& path, const double* data, hsize_t count) const;
  void append(const std::string& path, const uint32_t* data, hsize_t count) const;

  // Readers (tests, `shatter info`).
  bool exists(const std::string& path) const;
  std::vector<double> read_doubles(const std::string& path) const;
  std::vector<hsize_t> shape(const std::string& path) const;
  std::string read_attr_string(const std::string& object, const std::string& name) const;
  double read_attr_double(const std::string& object, const std::string& name) const;
  bool has_attr(const std::string& object, const std::string& name) const;
  std::string read_string(const std::string& path) const;

 private:
  H5Handle file_;
};

// Every dataset path in a file, in a fixed (name) order.
std::vector<std::string> list_datasets(const H5File& f);
// Raw bytes of a dataset, for bitwise comparisons.
std::vector<unsigned char> read_raw(const H5File& f, const std::string& path);

}  // namespace shatter
