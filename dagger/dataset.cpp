#include "dagger/dataset.hpp"

#include <hdf5.h>
#include <xxhash.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <tuple>
#include <utility>

#include "engine/atomic_file.hpp"
#include "engine/config_io.hpp"

namespace swarmsim::dagger {

namespace fs = std::filesystem;
using engine::ConfigError;

namespace {

// HDF5's own error stack printing is replaced by our messages.
void silence_hdf5() {
  static const bool once = [] { return H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr) >= 0; }();
  (void)once;
}

// An HDF5 identifier closed by the function that matches its kind.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }
  // Closes now; a file's close writes its last blocks, so its result matters.
  herr_t close() {
    const hid_t id = std::exchange(id_, hid_t(-1));
    return id >= 0 ? close_(id) : 0;
  }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

struct Io {
  std::string file;
  bool writing = false;  // a failed write is a WriteError (full disk), a failed read bad input
  [[noreturn]] void fail(const std::string& what) const {
    // HDF5 leaves the failed write's errno (EFBIG, ENOSPC) in place: it is the clearest reason.
    if (writing)
      throw engine::WriteError(file + ": " + what + (errno != 0 ? std::string(": ") + std::strerror(errno) : ""));
    throw ConfigError(file + ": " + what);
  }
  hid_t check(hid_t id, const std::string& what) const {
    if (id < 0) fail(what);
    return id;
  }
  void ok(herr_t rc, const char* what) const {
    if (rc < 0) fail(what);
  }
};

// Fixed little-endian types in the file, native types in memory.
template <class T>
struct Types;
template <>
struct Types<float> {
  static hid_t mem() { return H5T_NATIVE_FLOAT; }
  static hid_t disk() { return H5T_IEEE_F32LE; }
};
template <>
struct Types<int> {
  static hid_t mem() { return H5T_NATIVE_INT; }
  static hid_t disk() { return H5T_STD_I32LE; }
};
template <>
struct Types<std::uint8_t> {
  static hid_t mem() { return H5T_NATIVE_UINT8; }
  static hid_t disk() { return H5T_STD_U8LE; }
};
template <>
struct Types<std::uint64_t> {
  static hid_t mem() { return H5T_NATIVE_UINT64; }
  static hid_t disk() { return H5T_STD_U64LE; }
};

template <class T>
void write_dataset(const Io& io, hid_t loc, const char* name, const std::vector<hsize_t>& dims,
                   const std::vector<T>& values, bool compress) {
  Handle space(io.check(H5Screate_simple(int(dims.size()), dims.data(), nullptr), "H5Screate"), H5Sclose);
  Handle props(io.check(H5Pcreate(H5P_DATASET_CREATE), "H5Pcreate"), H5Pclose);
  // Depth is mostly max_range (open sky): shuffle + deflate shrink it several times, losslessly.
  if (compress && dims[0] > 0 && H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0) {
    std::vector<hsize_t> chunk = dims;
    chunk[0] = std::min<hsize_t>(dims[0], 64);
    io.ok(H5Pset_chunk(props.get(), int(chunk.size()), chunk.data()), "H5Pset_chunk");
    io.ok(H5Pset_shuffle(props.get()), "H5Pset_shuffle");
    io.ok(H5Pset_deflate(props.get(), 1), "H5Pset_deflate");
  }
  Handle set(io.check(H5Dcreate2(loc, name, Types<T>::disk(), space.get(), H5P_DEFAULT, props.get(),
                                 H5P_DEFAULT),
                      std::string("cannot create dataset ") + name),
             H5Dclose);
  if (!values.empty())
    io.ok(H5Dwrite(set.get(), Types<T>::mem(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()),
             "H5Dwrite");
}

template <class T>
void read_dataset(const Io& io, hid_t loc, const std::string& path, const std::vector<hsize_t>& dims,
                  std::vector<T>& values) {
  Handle set(io.check(H5Dopen2(loc, path.c_str(), H5P_DEFAULT), "missing dataset " + path), H5Dclose);
  Handle space(io.check(H5Dget_space(set.get()), "H5Dget_space " + path), H5Sclose);
  std::vector<hsize_t> got(dims.size());
  if (H5Sget_simple_extent_ndims(space.get()) != int(dims.size()) ||
      H5Sget_simple_extent_dims(space.get(), got.data(), nullptr) < 0 || got != dims)
    io.fail("dataset " + path + " has an unexpected shape");
  hsize_t size = 1;
  for (hsize_t x : dims) size *= x;
  values.resize(size);
  if (size > 0 && H5Dread(set.get(), Types<T>::mem(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0)
    io.fail("cannot read dataset " + path + " (truncated or corrupt)");
}

template <class T>
void write_attr(const Io& io, hid_t loc, const char* name, T value) {
  Handle space(io.check(H5Screate(H5S_SCALAR), "H5Screate"), H5Sclose);
  Handle attr(io.check(H5Acreate2(loc, name, Types<T>::disk(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
                       std::string("cannot create attribute ") + name),
              H5Aclose);
  io.ok(H5Awrite(attr.get(), Types<T>::mem(), &value), "H5Awrite");
}

template <class T>
T read_attr(const Io& io, hid_t loc, const std::string& where, const char* name) {
  Handle attr(io.check(H5Aopen(loc, name, H5P_DEFAULT), "missing attribute " + where + "@" + name), H5Aclose);
  T value{};
  if (H5Aread(attr.get(), Types<T>::mem(), &value) < 0) io.fail("cannot read attribute " + where + "@" + name);
  return value;
}

// Variable-length UTF-8, which h5py returns as str.
// A fixed-length UTF-8 string of `size` bytes. Not variable-length: those live in the global
// heap, which the 1.8 format does not checksum (libhdf5 overflowed on a corrupt one, fuzz_dataset),
// while a fixed-length attribute sits in its checksummed object header.
hid_t string_type(std::size_t size) {
  const hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, std::max<std::size_t>(size, 1));
  H5Tset_strpad(t, H5T_STR_NULLPAD);
  H5Tset_cset(t, H5T_CSET_UTF8);
  return t;
}

void write_string_attr(const Io& io, hid_t loc, const char* name, const std::string& value) {
  Handle type(io.check(string_type(value.size()), "H5Tcopy"), H5Tclose);
  Handle space(io.check(H5Screate(H5S_SCALAR), "H5Screate"), H5Sclose);
  Handle attr(io.check(H5Acreate2(loc, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
                       std::string("cannot create attribute ") + name),
              H5Aclose);
  const std::string padded = value.empty() ? std::string(1, '\0') : value;
  io.ok(H5Awrite(attr.get(), type.get(), padded.data()), "H5Awrite");
}

std::string read_string_attr(const Io& io, hid_t loc, const char* name) {
  const std::string what = std::string("attribute data@") + name;
  Handle attr(io.check(H5Aopen(loc, name, H5P_DEFAULT), "missing " + what), H5Aclose);
  Handle stored(io.check(H5Aget_type(attr.get()), "cannot read " + what), H5Tclose);
  Handle space(io.check(H5Aget_space(attr.get()), "cannot read " + what), H5Sclose);
  if (H5Tget_class(stored.get()) != H5T_STRING || H5Tis_variable_str(stored.get()) != 0 ||
      H5Sget_simple_extent_npoints(space.get()) != 1)
    io.fail(what + ": not a fixed-length string");
  const std::size_t size = H5Tget_size(stored.get());
  if (size == 0 || size > (std::size_t(1) << 26)) io.fail(what + ": implausible length");
  std::string value(size, '\0');  // read as stored: UTF-8 from swarmsim, ASCII from h5py
  io.ok(H5Aread(attr.get(), stored.get(), value.data()), "cannot read attribute");
  value.resize(std::strlen(value.c_str()));  // NUL padding
  return value;
}

template <class T>
void hash(XXH3_state_t* h, const std::vector<T>& v) {
  XXH3_64bits_update(h, v.data(), v.size() * sizeof(T));
}

// XXH3-64 over every demo's identity and arrays, in file order.
std::uint64_t checksum(const std::vector<Demo>& demos) {
  XXH3_state_t* h = XXH3_createState();
  XXH3_64bits_reset(h);
  for (const Demo& d : demos) {
    const std::uint64_t head[6] = {std::uint64_t(d.episode), std::uint64_t(d.agent), d.seed,
                                   std::uint64_t(d.success), std::uint64_t(d.seq.ticks),
                                   std::uint64_t(d.seq.max_boxes)};
    XXH3_64bits_update(h, head, sizeof head);
    hash(h, d.seq.detections);
    hash(h, d.seq.detection_count);
    hash(h, d.seq.depth);
    hash(h, d.seq.imu);
    hash(h, d.seq.actions);
    hash(h, d.executed_expert);
  }
  const std::uint64_t value = XXH3_64bits_digest(h);
  XXH3_freeState(h);
  return value;
}

std::string demo_name(const Demo& d) {
  return "demo_" + std::to_string(d.episode) + "_" + std::to_string(d.agent);
}

}  // namespace

std::string iteration_file(const std::string& dir, int iteration) {
  return (fs::path(dir) / "data" / ("iter_" + std::to_string(iteration) + ".h5")).string();
}

void write_iteration(const std::string& dir, const IterationData& data) {
  silence_hdf5();
  const std::string final_path = iteration_file(dir, data.iteration);
  const std::string tmp = engine::temporary_path(final_path);
  fs::create_directories(fs::path(final_path).parent_path());
  const Io io{final_path, /*writing=*/true};
  errno = 0;
  try {
    // The 1.8 file format checksums the superblock and every object header, so a reader's HDF5
    // refuses a corrupted file's metadata instead of trusting it (h5py reads it the same).
    Handle fapl(io.check(H5Pcreate(H5P_FILE_ACCESS), "H5Pcreate"), H5Pclose);
    io.ok(H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_V18), "H5Pset_libver_bounds");
    Handle file(io.check(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()), "cannot create"),
                H5Fclose);
    {
      Handle root(
          io.check(H5Gcreate2(file.get(), "data", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "H5Gcreate data"),
          H5Gclose);
      long long total = 0;
      for (const Demo& d : data.demos) {
        const auto& s = d.seq;
        const hsize_t T = hsize_t(s.ticks);
        const hsize_t H = hsize_t(data.depth_height), W = hsize_t(data.depth_width);
        if (s.depth.size() != T * H * W || s.actions.size() != T * 3 || d.executed_expert.size() != T)
          io.fail("demo " + demo_name(d) + ": arrays do not match its " + std::to_string(T) + " ticks");
        Handle g(io.check(H5Gcreate2(root.get(), demo_name(d).c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                          "H5Gcreate " + demo_name(d)),
                 H5Gclose);
        Handle obs(io.check(H5Gcreate2(g.get(), "obs", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "H5Gcreate obs"),
                   H5Gclose);
        write_dataset(io, obs.get(), "detections", {T, hsize_t(s.max_boxes), 4}, s.detections, false);
        write_dataset(io, obs.get(), "detection_count", {T}, s.detection_count, false);
        write_dataset(io, obs.get(), "depth", {T, H, W}, s.depth, true);
        write_dataset(io, obs.get(), "imu", {T, hsize_t(s.imu_size)}, s.imu, false);
        write_dataset(io, g.get(), "actions", {T, 3}, s.actions, false);
        write_dataset(io, g.get(), "executed_expert", {T}, d.executed_expert, false);
        write_attr<int>(io, g.get(), "num_samples", s.ticks);
        write_attr<int>(io, g.get(), "episode", d.episode);
        write_attr<int>(io, g.get(), "agent", d.agent);
        write_attr<std::uint64_t>(io, g.get(), "seed", d.seed);
        write_attr<std::uint8_t>(io, g.get(), "success", d.success ? 1 : 0);
        total += s.ticks;
      }
      write_attr<int>(io, root.get(), "iteration", data.iteration);
      write_attr<std::uint64_t>(io, root.get(), "seed", data.seed);
      write_attr<std::uint64_t>(io, root.get(), "total", std::uint64_t(total));
      write_attr<int>(io, root.get(), "num_demos", int(data.demos.size()));
      write_attr<std::uint64_t>(io, root.get(), "checksum", checksum(data.demos));
      write_string_attr(io, root.get(), "config", data.config);
    }
    io.ok(file.close(), "cannot finish the file");
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);  // never leave a partial dataset behind, even under the temporary name
    throw;
  }
  engine::commit_file(tmp, final_path);
}

IterationData read_iteration(const std::string& path) {
  silence_hdf5();
  const Io io{path};
  if (!fs::exists(path)) io.fail("dataset file does not exist");
  // libhdf5 trusts the metadata of the older formats (superblock 0 and 1, no checksums) and
  // overflows its buffers on a corrupt one (fuzz_dataset); only the checksummed format is opened.
  unsigned char head[9] = {};
  std::ifstream(path, std::ios::binary).read(reinterpret_cast<char*>(head), sizeof head);
  if (std::memcmp(head, "\x89HDF\r\n\x1a\n", 8) != 0) io.fail("not an HDF5 file (truncated or corrupt)");
  if (head[8] < 2)
    io.fail("an HDF5 file of the format without checksums (superblock " + std::to_string(head[8]) +
            "), as swarmsim wrote before issue 30; convert it once with "
            "/usr/bin/python3 dagger/examples/upgrade_dataset.py " + path);
  Handle file(io.check(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT),
                       "not a readable HDF5 file (truncated or corrupt)"),
              H5Fclose);
  Handle root(io.check(H5Gopen2(file.get(), "data", H5P_DEFAULT), "missing group /data"), H5Gclose);
  IterationData data;
  data.iteration = read_attr<int>(io, root.get(), "data", "iteration");
  data.seed = read_attr<std::uint64_t>(io, root.get(), "data", "seed");
  data.config = read_string_attr(io, root.get(), "config");
  const int num_demos = read_attr<int>(io, root.get(), "data", "num_demos");
  const std::uint64_t expect = read_attr<std::uint64_t>(io, root.get(), "data", "checksum");

  std::vector<std::tuple<int, int, std::string>> names;  // (episode, agent, name)
  const auto collect_name = [](hid_t, const char* name, const H5L_info_t*, void* out) -> herr_t {
    int e = 0, a = 0;
    char tail = 0;
    if (std::sscanf(name, "demo_%d_%d%c", &e, &a, &tail) == 2)
      static_cast<decltype(names)*>(out)->emplace_back(e, a, name);
    return 0;
  };
  if (H5Literate(root.get(), H5_INDEX_NAME, H5_ITER_NATIVE, nullptr, collect_name, &names) < 0)
    io.fail("cannot list the demos of /data (truncated or corrupt)");
  std::sort(names.begin(), names.end());
  if (int(names.size()) != num_demos)
    io.fail("holds " + std::to_string(names.size()) + " demos, data@num_demos says " + std::to_string(num_demos));

  for (const auto& [episode, agent, name] : names) {
    Handle g(io.check(H5Gopen2(root.get(), name.c_str(), H5P_DEFAULT), "cannot open /data/" + name), H5Gclose);
    Demo d;
    d.episode = episode;
    d.agent = agent;
    d.seed = read_attr<std::uint64_t>(io, g.get(), name, "seed");
    d.success = read_attr<std::uint8_t>(io, g.get(), name, "success") != 0;
    const int T = read_attr<int>(io, g.get(), name, "num_samples");
    if (T < 0) io.fail(name + "@num_samples is negative");
    // Shapes come from the datasets themselves; every one must agree with num_samples.
    Handle det(io.check(H5Dopen2(g.get(), "obs/detections", H5P_DEFAULT), "missing " + name + "/obs/detections"),
               H5Dclose);
    Handle det_space(io.check(H5Dget_space(det.get()), "H5Dget_space"), H5Sclose);
    hsize_t det_dims[3] = {0, 0, 0};
    if (H5Sget_simple_extent_ndims(det_space.get()) != 3 ||
        H5Sget_simple_extent_dims(det_space.get(), det_dims, nullptr) < 0)
      io.fail(name + "/obs/detections is not (T, K, 4)");
    Handle depth(io.check(H5Dopen2(g.get(), "obs/depth", H5P_DEFAULT), "missing " + name + "/obs/depth"), H5Dclose);
    Handle depth_space(io.check(H5Dget_space(depth.get()), "H5Dget_space"), H5Sclose);
    hsize_t depth_dims[3] = {0, 0, 0};
    if (H5Sget_simple_extent_ndims(depth_space.get()) != 3 ||
        H5Sget_simple_extent_dims(depth_space.get(), depth_dims, nullptr) < 0)
      io.fail(name + "/obs/depth is not (T, H, W)");
    Handle imu(io.check(H5Dopen2(g.get(), "obs/imu", H5P_DEFAULT), "missing " + name + "/obs/imu"), H5Dclose);
    Handle imu_space(io.check(H5Dget_space(imu.get()), "H5Dget_space"), H5Sclose);
    hsize_t imu_dims[2] = {0, 0};
    // The IMU vector, and the altitude after it when the run's student reads it (student.altitude_input).
    if (H5Sget_simple_extent_ndims(imu_space.get()) != 2 || H5Sget_simple_extent_dims(imu_space.get(), imu_dims, nullptr) < 0 ||
        (imu_dims[1] != hsize_t(engine::kImuSize) && imu_dims[1] != hsize_t(engine::kImuSize + 1)))
      io.fail(name + "/obs/imu is not (T, " + std::to_string(engine::kImuSize) + ") or (T, " +
              std::to_string(engine::kImuSize + 1) + ")");
    data.depth_height = int(depth_dims[1]);
    data.depth_width = int(depth_dims[2]);
    const hsize_t t = hsize_t(T);
    d.seq.ticks = T;
    d.seq.max_boxes = int(det_dims[1]);
    d.seq.imu_size = int(imu_dims[1]);
    read_dataset(io, root.get(), name + "/obs/detections", {t, det_dims[1], 4}, d.seq.detections);
    read_dataset(io, root.get(), name + "/obs/detection_count", {t}, d.seq.detection_count);
    read_dataset(io, root.get(), name + "/obs/depth", {t, depth_dims[1], depth_dims[2]}, d.seq.depth);
    read_dataset(io, root.get(), name + "/obs/imu", {t, imu_dims[1]}, d.seq.imu);
    read_dataset(io, root.get(), name + "/actions", {t, 3}, d.seq.actions);
    read_dataset(io, root.get(), name + "/executed_expert", {t}, d.executed_expert);
    data.demos.push_back(std::move(d));
  }
  if (checksum(data.demos) != expect) io.fail("checksum mismatch (the file is corrupt)");
  return data;
}

void weigh_takeovers(Demo& d, int iteration, const TakeoverWeighting& w) {
  d.seq.weight.clear();
  if (iteration == 0 || w.weight == 1) return;
  const int T = d.seq.ticks;
  d.seq.weight.assign(T, 1.0f);
  for (int t = 0; t < T; ++t)
    if (d.executed_expert[t])
      for (int u = std::max(0, t - w.lead_ticks); u <= t; ++u) d.seq.weight[u] = float(w.weight);
}

std::vector<policies::Sequence> load_sequences(const std::string& dir, int last,
                                               const TakeoverWeighting& w) {
  std::vector<policies::Sequence> out;
  for (int k = 0; k <= last; ++k) {
    IterationData data = read_iteration(iteration_file(dir, k));
    if (data.iteration != k)
      throw ConfigError(iteration_file(dir, k) + ": holds iteration " + std::to_string(data.iteration));
    for (Demo& d : data.demos) {
      weigh_takeovers(d, k, w);
      out.push_back(std::move(d.seq));
    }
  }
  return out;
}

}  // namespace swarmsim::dagger
