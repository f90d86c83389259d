// A truncated file, a flipped byte inside a dataset, a missing dataset and a file from a newer
// version are each refused with their own message.

#include "core/errors.hpp"
#include "io/run_file.hpp"
#include "observe/observables.hpp"
#include "support/systems.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

using namespace gouge;
using namespace gouge::test;
namespace fs = std::filesystem;

namespace {

class CorruptFile : public ::testing::Test {
protected:
    void SetUp() override {
        dir = fs::temp_directory_path() / ("gouge_corrupt_" + std::to_string(getpid()));
        fs::create_directories(dir);
        good = (dir / "good.h5").string();
        Simulation s = sheared_packing(8, 4);
        s.prepare();
        s.advance(50);
        write_run_file(good, s, nlohmann::json::object(), current_provenance({}));
    }
    std::string copy(const std::string& name) {
        const std::string p = (dir / name).string();
        fs::copy_file(good, p, fs::copy_options::overwrite_existing);
        return p;
    }
    static std::string message(const std::string& path) {
        try {
            read_run_file(path);
        } catch (const CorruptFileError& e) {
            return e.what();
        }
        return "(accepted)";
    }
    fs::path dir;
    std::string good;
};

TEST_F(CorruptFile, TheIntactFileIsAccepted) {
    EXPECT_EQ(message(good), "(accepted)");
}

TEST_F(CorruptFile, TruncatedFileIsRefused) {
    const std::string p = copy("truncated.h5");
    fs::resize_file(p, fs::file_size(p) / 2);
    EXPECT_NE(message(p).find("not a readable HDF5 file"), std::string::npos) << message(p);
}

TEST_F(CorruptFile, FlippedByteInADatasetIsRefused) {
    const std::string p = copy("flipped.h5");
    // Find the position dataset's storage and flip one byte in it.
    haddr_t offset;
    {
        const hid_t f = H5Fopen(p.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
        const hid_t d = H5Dopen2(f, "/state/position", H5P_DEFAULT);
        offset = H5Dget_offset(d);
        H5Dclose(d);
        H5Fclose(f);
    }
    ASSERT_NE(offset, HADDR_UNDEF);
    std::fstream io(p, std::ios::in | std::ios::out | std::ios::binary);
    io.seekg(static_cast<std::streamoff>(offset + 100));
    char byte;
    io.read(&byte, 1);
    byte ^= 0x10;
    io.seekp(static_cast<std::streamoff>(offset + 100));
    io.write(&byte, 1);
    io.close();
    EXPECT_NE(message(p).find("checksum mismatch in dataset /state/position"), std::string::npos)
        << message(p);
}

TEST_F(CorruptFile, MissingDatasetIsRefused) {
    const std::string p = copy("missing.h5");
    const hid_t f = H5Fopen(p.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    H5Ldelete(f, "/pairs/shear_spring", H5P_DEFAULT);
    H5Fclose(f);
    EXPECT_NE(message(p).find("missing dataset /pairs/shear_spring"), std::string::npos)
        << message(p);
}

TEST_F(CorruptFile, NewerVersionIsRefused) {
    const std::string p = copy("newer.h5");
    const hid_t f = H5Fopen(p.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    const hid_t a = H5Aopen(f, "format_version", H5P_DEFAULT);
    const std::int64_t v = run_file_format_version + 1;
    H5Awrite(a, H5T_NATIVE_INT64, &v);
    H5Aclose(a);
    H5Fclose(f);
    EXPECT_NE(message(p).find("written by a newer gouge"), std::string::npos) << message(p);
}

// Version 2 added /forcefield/local_damping and /forcefield/restitution, version 3
// /series/kinetic_energy_bulk, version 5 the substrate's stresses, the gouge thickness and the
// per-group slip/stick ratios: they round-trip, and older files (without them) are still read,
// with no local damping, no dashpot, and the missing series columns NaN over their samples.
TEST_F(CorruptFile, OlderVersionsAreReadWithoutWhatTheyDidNotHave) {
    Simulation s = sheared_packing(8, 4);
    s.ff.local_damping = 0.3;
    s.ff.material[0].restitution = 0.7;
    s.sample_every = 10;
    s.prepare();
    s.advance(50);
    const std::string p = (dir / "v3.h5").string();
    write_run_file(p, s, nlohmann::json::object(), current_provenance({}));
    const RestoredRun v3 = read_run_file(p);
    EXPECT_EQ(v3.format_version, run_file_format_version);
    EXPECT_EQ(v3.sim.ff.local_damping, 0.3);
    EXPECT_EQ(v3.sim.ff.material[0].restitution, 0.7);
    EXPECT_EQ(v3.sim.ff.material[1].restitution, 1.0);
    ASSERT_GT(v3.sim.series.rows(), 2u);
    EXPECT_EQ(v3.sim.series.column("kinetic_energy_bulk"), s.series.column("kinetic_energy_bulk"));

    const auto downgrade = [&p](std::int64_t version, std::initializer_list<const char*> gone) {
        const hid_t f = H5Fopen(p.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
        for (const char* path : gone) H5Ldelete(f, path, H5P_DEFAULT);
        const hid_t a = H5Aopen(f, "format_version", H5P_DEFAULT);
        H5Awrite(a, H5T_NATIVE_INT64, &version);
        H5Aclose(a);
        H5Fclose(f);
    };
    const auto names = observable_names();  // version 5 added the columns after the bulk K
    const std::vector<std::string> added_in_5(
        std::find(names.begin(), names.end(), "kinetic_energy_bulk") + 1, names.end());
    ASSERT_EQ(added_in_5.size(), 7u);
    for (const std::string& c : added_in_5) {  // the same values, NaN where no ratio is defined
        const auto &read = v3.sim.series.column(c), &written = s.series.column(c);
        ASSERT_EQ(read.size(), written.size()) << c;
        for (size_t k = 0; k < read.size(); ++k)
            EXPECT_TRUE(read[k] == written[k] || (std::isnan(read[k]) && std::isnan(written[k])))
                << c;
    }
    {
        const hid_t f = H5Fopen(p.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
        for (const std::string& c : added_in_5) H5Ldelete(f, ("/series/" + c).c_str(), H5P_DEFAULT);
        H5Fclose(f);
    }
    downgrade(4, {});
    const RestoredRun v4 = read_run_file(p);
    EXPECT_EQ(v4.format_version, 4);
    for (const std::string& c : added_in_5)
        for (double x : v4.sim.series.column(c)) EXPECT_TRUE(std::isnan(x)) << c;
    EXPECT_EQ(v4.sim.series.column("kinetic_energy_bulk"), s.series.column("kinetic_energy_bulk"));
    EXPECT_EQ(v4.sim.series.column("mu"), s.series.column("mu"));

    downgrade(2, {"/series/kinetic_energy_bulk"});
    const RestoredRun v2 = read_run_file(p);
    EXPECT_EQ(v2.format_version, 2);
    EXPECT_EQ(v2.sim.ff.local_damping, 0.3);
    EXPECT_EQ(v2.sim.series.rows(), s.series.rows());
    for (double k : v2.sim.series.column("kinetic_energy_bulk")) EXPECT_TRUE(std::isnan(k));
    EXPECT_EQ(v2.sim.series.column("kinetic_energy"), s.series.column("kinetic_energy"));
    EXPECT_EQ(read_series(p).rows(), s.series.rows());

    downgrade(1, {"/forcefield/local_damping", "/forcefield/restitution"});
    const RestoredRun v1 = read_run_file(p);
    EXPECT_EQ(v1.format_version, 1);
    EXPECT_EQ(v1.sim.ff.local_damping, 0.0);
    EXPECT_EQ(v1.sim.ff.material[0].restitution, 1.0);
    EXPECT_EQ(v1.sim.step, s.step);
}

TEST_F(CorruptFile, ANonGougeFileIsRefused) {
    const std::string p = (dir / "other.h5").string();
    const hid_t f = H5Fcreate(p.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    H5Fclose(f);
    EXPECT_NE(message(p).find("not a gouge run file"), std::string::npos) << message(p);
}

}  // namespace
