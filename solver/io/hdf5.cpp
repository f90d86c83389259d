#include "io/hdf5.hpp"

#include "core/errors.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>

namespace gouge::h5 {

Handle& Handle::operator=(Handle&& o) noexcept {
    if (this != &o) {
        reset();
        id_ = o.id_;
        close_ = o.close_;
        o.id_ = -1;
    }
    return *this;
}

void Handle::reset() {
    if (id_ >= 0 && close_) close_(id_);
    id_ = -1;
}

void silence_errors() {
    // Before the library's first call: no atexit clean-up. After a failed write (a full disk) the
    // file cannot be closed, and libhdf5's own close at exit then crashes on it (observed with
    // Debian's 1.10.8: a segfault in H5F__close_cb after the error was reported). Every file is
    // closed explicitly, so the clean-up has nothing else to do.
    static const bool once = [] {
        H5dont_atexit();
        return true;
    }();
    (void)once;
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

File File::create(const std::string& path) {
    silence_errors();
    File f;
    f.path_ = path;
    errno = 0;
    const hid_t id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (id < 0) throw IoError(path + ": cannot create the HDF5 file" + os_cause());
    f.h_ = Handle(id, H5Fclose);
    return f;
}

File File::open_read(const std::string& path) {
    silence_errors();
    File f;
    f.path_ = path;
#if H5_VERSION_GE(1, 12, 0)
    const htri_t readable = H5Fis_accessible(path.c_str(), H5P_DEFAULT);
#else
    const htri_t readable = H5Fis_hdf5(path.c_str());
#endif
    if (readable <= 0)
        throw CorruptFileError(path + ": not a readable HDF5 file (missing, truncated or corrupt)");
    const hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (id < 0)
        throw CorruptFileError(path + ": not a readable HDF5 file (missing, truncated or corrupt)");
    f.h_ = Handle(id, H5Fclose);
    std::error_code ec;
    f.bytes_ = std::filesystem::file_size(path, ec);
    if (ec) f.bytes_ = 0;
    return f;
}

void File::close() {
    if (!h_.valid()) return;
    errno = 0;
    if (H5Fclose(h_.release()) < 0) throw IoError(path_ + ": close failed" + os_cause());
}

void File::flush() {
    errno = 0;
    if (H5Fflush(h_.id(), H5F_SCOPE_GLOBAL) < 0)
        throw IoError(path_ + ": flush failed" + os_cause());
}

void make_group(const File& f, const std::string& path) {
    errno = 0;
    Handle g(H5Gcreate2(f.id(), path.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
    if (!g.valid()) throw IoError(f.path() + ": cannot create group " + path + os_cause());
}

bool exists(const File& f, const std::string& path) {
    // Check each component: H5Lexists fails on a missing intermediate group.
    size_t pos = 1;
    while (true) {
        const size_t next = path.find('/', pos);
        const std::string part = path.substr(0, next);
        if (H5Lexists(f.id(), part.c_str(), H5P_DEFAULT) <= 0) return false;
        if (next == std::string::npos) return true;
        pos = next + 1;
    }
}

std::vector<std::string> children(const File& f, const std::string& group) {
    std::vector<std::string> names;
    Handle g(H5Gopen2(f.id(), group.c_str(), H5P_DEFAULT), H5Gclose);
    if (!g.valid()) throw CorruptFileError(f.path() + ": missing group " + group);
    H5G_info_t info;
    if (H5Gget_info(g.id(), &info) < 0)
        throw CorruptFileError(f.path() + ": cannot list group " + group);
    for (hsize_t k = 0; k < info.nlinks; ++k) {
        const ssize_t len =
            H5Lget_name_by_idx(g.id(), ".", H5_INDEX_NAME, H5_ITER_INC, k, nullptr, 0, H5P_DEFAULT);
        if (len < 0) throw CorruptFileError(f.path() + ": cannot list group " + group);
        std::string name(static_cast<size_t>(len), '\0');
        H5Lget_name_by_idx(g.id(), ".", H5_INDEX_NAME, H5_ITER_INC, k, name.data(),
                           static_cast<size_t>(len) + 1, H5P_DEFAULT);
        names.push_back(name);
    }
    return names;
}

namespace {

// FNV-1a, 64 bit, over the dataset's bytes: every dataset carries it as attribute "fnv1a64", so a
// flipped byte is caught when the dataset is read.
std::int64_t fnv1a64(const void* data, size_t bytes) {
    std::uint64_t h = 1469598103934665603ull;
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t k = 0; k < bytes; ++k) {
        h ^= p[k];
        h *= 1099511628211ull;
    }
    return static_cast<std::int64_t>(h);
}

void write_raw(const File& f, const std::string& path, hid_t type, const void* data, size_t rows,
               size_t cols) {
    hsize_t dims[2] = {rows, cols};
    errno = 0;
    Handle space(H5Screate_simple(cols == 1 ? 1 : 2, dims, nullptr), H5Sclose);
    Handle ds(
        H5Dcreate2(f.id(), path.c_str(), type, space.id(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
        H5Dclose);
    if (!ds.valid()) throw IoError(f.path() + ": cannot create dataset " + path + os_cause());
    if (rows * cols > 0 && H5Dwrite(ds.id(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
        throw IoError(f.path() + ": cannot write dataset " + path + os_cause());
    const std::int64_t sum = fnv1a64(data, rows * cols * H5Tget_size(type));
    Handle aspace(H5Screate(H5S_SCALAR), H5Sclose);
    Handle a(
        H5Acreate2(ds.id(), "fnv1a64", H5T_NATIVE_INT64, aspace.id(), H5P_DEFAULT, H5P_DEFAULT),
        H5Aclose);
    if (!a.valid() || H5Awrite(a.id(), H5T_NATIVE_INT64, &sum) < 0)
        throw IoError(f.path() + ": cannot write the checksum of " + path + os_cause());
}

Handle open_dataset(const File& f, const std::string& path) {
    if (!exists(f, path)) throw CorruptFileError(f.path() + ": missing dataset " + path);
    Handle ds(H5Dopen2(f.id(), path.c_str(), H5P_DEFAULT), H5Dclose);
    if (!ds.valid()) throw CorruptFileError(f.path() + ": cannot open dataset " + path);
    return ds;
}

// The dataset's stored checksum against its bytes as read (CorruptFileError if absent or not
// equal).
void check_checksum(const File& f, const Handle& ds, const std::string& path, const void* data,
                    size_t bytes) {
    std::int64_t stored = 0;
    if (H5Aexists(ds.id(), "fnv1a64") <= 0)
        throw CorruptFileError(f.path() + ": dataset " + path + " has no checksum");
    Handle a(H5Aopen(ds.id(), "fnv1a64", H5P_DEFAULT), H5Aclose);
    if (!a.valid() || H5Aread(a.id(), H5T_NATIVE_INT64, &stored) < 0)
        throw CorruptFileError(f.path() + ": cannot read the checksum of " + path);
    if (stored != fnv1a64(data, bytes))
        throw CorruptFileError(f.path() + ": checksum mismatch in dataset " + path +
                               " (the file is corrupt)");
}

template <class T>
std::vector<T> read_raw(const File& f, const std::string& path, hid_t type, Shape* s) {
    const Shape sh = shape(f, path);
    if (s) *s = sh;
    std::vector<T> out(sh.rows * sh.cols);
    Handle ds = open_dataset(f, path);
    if (!out.empty() && H5Dread(ds.id(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
        throw CorruptFileError(f.path() + ": cannot read dataset " + path +
                               " (truncated or corrupt)");
    check_checksum(f, ds, path, out.data(), out.size() * sizeof(T));
    return out;
}

void collect_datasets(const File& f, const std::string& group, std::vector<std::string>& out,
                      int depth = 0) {
    if (depth > 8)  // gouge's files nest three deep; a corrupt file may link a group into itself
        throw CorruptFileError(f.path() + ": groups nested deeper than 8 at " + group +
                               " (corrupt)");
    for (const std::string& name : children(f, group)) {
        const std::string path = (group == "/" ? "/" : group + "/") + name;
        Handle o(H5Oopen(f.id(), path.c_str(), H5P_DEFAULT), H5Oclose);
        if (!o.valid()) throw CorruptFileError(f.path() + ": cannot open object " + path);
        const H5I_type_t type = H5Iget_type(o.id());
        if (type == H5I_GROUP)
            collect_datasets(f, path, out, depth + 1);
        else if (type == H5I_DATASET)
            out.push_back(path);
    }
}

Handle open_object(const File& f, const std::string& path) {
    Handle o(H5Oopen(f.id(), path.c_str(), H5P_DEFAULT), H5Oclose);
    if (!o.valid()) throw CorruptFileError(f.path() + ": missing object " + path);
    return o;
}

Handle open_attr(const File& f, const std::string& path, const std::string& name) {
    Handle o = open_object(f, path);
    if (H5Aexists(o.id(), name.c_str()) <= 0)
        throw CorruptFileError(f.path() + ": missing attribute " + name + " on " + path);
    Handle a(H5Aopen(o.id(), name.c_str(), H5P_DEFAULT), H5Aclose);
    if (!a.valid()) throw CorruptFileError(f.path() + ": cannot open attribute " + name);
    return a;
}

void write_attr(const File& f, const std::string& path, const std::string& name, hid_t type,
                const void* v) {
    Handle o = open_object(f, path);
    Handle space(H5Screate(H5S_SCALAR), H5Sclose);
    Handle a(H5Acreate2(o.id(), name.c_str(), type, space.id(), H5P_DEFAULT, H5P_DEFAULT),
             H5Aclose);
    if (!a.valid() || H5Awrite(a.id(), type, v) < 0)
        throw IoError(f.path() + ": cannot write attribute " + name + " on " + path + os_cause());
}

}  // namespace

std::uint64_t verify_checksums(const File& f) {
    std::vector<std::string> datasets;
    collect_datasets(f, "/", datasets);
    std::uint64_t bytes = 0;
    std::vector<unsigned char> buffer;
    for (const std::string& path : datasets) {
        Handle ds = open_dataset(f, path);
        Handle file_type(H5Dget_type(ds.id()), H5Tclose);
        Handle type(H5Tget_native_type(file_type.id(), H5T_DIR_ASCEND), H5Tclose);
        Handle space(H5Dget_space(ds.id()), H5Sclose);
        const hssize_t n = H5Sget_simple_extent_npoints(space.id());
        if (!type.valid() || !space.valid() || n < 0)
            throw CorruptFileError(f.path() + ": cannot read the layout of dataset " + path);
        if (static_cast<long double>(n) * H5Tget_size(type.id()) >
            static_cast<long double>(f.bytes()))
            throw CorruptFileError(f.path() + ": dataset " + path + " declares more bytes than " +
                                   "the file holds (corrupt)");
        buffer.resize(static_cast<size_t>(n) * H5Tget_size(type.id()));
        if (!buffer.empty() &&
            H5Dread(ds.id(), type.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer.data()) < 0)
            throw CorruptFileError(f.path() + ": cannot read dataset " + path +
                                   " (truncated or corrupt)");
        check_checksum(f, ds, path, buffer.data(), buffer.size());
        bytes += buffer.size();
    }
    return bytes;
}

void write(const File& f, const std::string& path, const double* d, size_t r, size_t c) {
    write_raw(f, path, H5T_NATIVE_DOUBLE, d, r, c);
}
void write(const File& f, const std::string& path, const std::int64_t* d, size_t r, size_t c) {
    write_raw(f, path, H5T_NATIVE_INT64, d, r, c);
}
void write(const File& f, const std::string& path, const std::int32_t* d, size_t r, size_t c) {
    write_raw(f, path, H5T_NATIVE_INT32, d, r, c);
}
void write(const File& f, const std::string& path, const std::uint8_t* d, size_t r, size_t c) {
    write_raw(f, path, H5T_NATIVE_UINT8, d, r, c);
}

void write_string(const File& f, const std::string& path, const std::string& text) {
    write_raw(f, path, H5T_NATIVE_UINT8, text.data(), text.size(), 1);
    attr(f, path, "encoding", std::string("utf-8 text"));
}

Shape shape(const File& f, const std::string& path) {
    Handle ds = open_dataset(f, path);
    Handle space(H5Dget_space(ds.id()), H5Sclose);
    const int rank = H5Sget_simple_extent_ndims(space.id());
    if (rank < 1 || rank > 2) throw CorruptFileError(f.path() + ": bad rank of " + path);
    hsize_t dims[2] = {0, 1};
    H5Sget_simple_extent_dims(space.id(), dims, nullptr);
    if (static_cast<long double>(dims[0]) * dims[1] > static_cast<long double>(f.bytes()))
        throw CorruptFileError(f.path() + ": dataset " + path + " declares " +
                               std::to_string(dims[0]) + " x " + std::to_string(dims[1]) +
                               " values, more than the file's " + std::to_string(f.bytes()) +
                               " bytes hold (corrupt)");
    return {static_cast<size_t>(dims[0]), rank == 2 ? static_cast<size_t>(dims[1]) : 1};
}

std::vector<double> read_double(const File& f, const std::string& path, Shape* s) {
    return read_raw<double>(f, path, H5T_NATIVE_DOUBLE, s);
}
std::vector<std::int64_t> read_int64(const File& f, const std::string& path, Shape* s) {
    return read_raw<std::int64_t>(f, path, H5T_NATIVE_INT64, s);
}
std::vector<std::int32_t> read_int32(const File& f, const std::string& path, Shape* s) {
    return read_raw<std::int32_t>(f, path, H5T_NATIVE_INT32, s);
}
std::vector<std::uint8_t> read_uint8(const File& f, const std::string& path, Shape* s) {
    return read_raw<std::uint8_t>(f, path, H5T_NATIVE_UINT8, s);
}
std::string read_string(const File& f, const std::string& path) {
    const auto bytes = read_uint8(f, path);
    return std::string(bytes.begin(), bytes.end());
}

void attr(const File& f, const std::string& path, const std::string& name, const std::string& v) {
    Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(type.id(), v.empty() ? 1 : v.size());
    H5Tset_strpad(type.id(), H5T_STR_NULLPAD);
    write_attr(f, path, name, type.id(), v.empty() ? "" : v.data());
}
void attr(const File& f, const std::string& path, const std::string& name, double v) {
    write_attr(f, path, name, H5T_NATIVE_DOUBLE, &v);
}
void attr(const File& f, const std::string& path, const std::string& name, std::int64_t v) {
    write_attr(f, path, name, H5T_NATIVE_INT64, &v);
}

bool has_attr(const File& f, const std::string& path, const std::string& name) {
    Handle o(H5Oopen(f.id(), path.c_str(), H5P_DEFAULT), H5Oclose);
    return o.valid() && H5Aexists(o.id(), name.c_str()) > 0;
}

std::string attr_string(const File& f, const std::string& path, const std::string& name) {
    Handle a = open_attr(f, path, name);
    Handle type(H5Aget_type(a.id()), H5Tclose);
    if (H5Tget_class(type.id()) != H5T_STRING)
        throw CorruptFileError(f.path() + ": attribute " + name + " is not a string");
    const size_t size = H5Tget_size(type.id());
    std::string s(size, '\0');
    Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(mem.id(), size);
    H5Tset_strpad(mem.id(), H5T_STR_NULLPAD);
    if (H5Aread(a.id(), mem.id(), s.data()) < 0)
        throw CorruptFileError(f.path() + ": cannot read attribute " + name);
    while (!s.empty() && s.back() == '\0') s.pop_back();
    return s;
}

double attr_double(const File& f, const std::string& path, const std::string& name) {
    Handle a = open_attr(f, path, name);
    double v = 0;
    if (H5Aread(a.id(), H5T_NATIVE_DOUBLE, &v) < 0)
        throw CorruptFileError(f.path() + ": cannot read attribute " + name);
    return v;
}

std::int64_t attr_int64(const File& f, const std::string& path, const std::string& name) {
    Handle a = open_attr(f, path, name);
    std::int64_t v = 0;
    if (H5Aread(a.id(), H5T_NATIVE_INT64, &v) < 0)
        throw CorruptFileError(f.path() + ": cannot read attribute " + name);
    return v;
}

}  // namespace gouge::h5
