// tests/support/cloud.hpp - what the cloud suites share (tests/ply_test.cpp,
// tests/pcd_test.cpp): a scratch directory per test, and columns compared bit for bit.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "tframe/cloud.hpp"

namespace tframe::test {

/// A fixture with a fresh directory per test, <temp>/<prefix><pid>_<test>, removed after it.
class ScratchDirTest : public ::testing::Test {
protected:
    explicit ScratchDirTest(std::string prefix) : prefix_(std::move(prefix)) {}
    void SetUp() override {
        dir = std::filesystem::temp_directory_path() /
              (prefix_ + std::to_string(::getpid()) + "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
        std::filesystem::remove_all(dir);
        std::filesystem::create_directories(dir);
    }
    void TearDown() override { std::filesystem::remove_all(dir); }
    std::string path(const std::string& name) const { return (dir / name).string(); }
    /// Writes `bytes` as the file `name` in the directory.
    void write(const std::string& name, const std::string& bytes) const {
        std::ofstream(path(name), std::ios::binary) << bytes;
    }
    std::filesystem::path dir;

private:
    std::string prefix_;
};

/// Bitwise equality of two columns' values (NaN payloads and signed zeros included),
/// whatever their list offsets (a PCD array and the PLY list it became hold the same).
inline bool same_value_bits(const cloud::Column& a, const cloud::Column& b) {
    if (a.type() != b.type() || a.value_count() != b.value_count()) return false;
    return std::visit(
        [&](const auto& va) {
            using V = typename std::decay_t<decltype(va)>::value_type;
            const auto& vb = std::get<std::vector<V>>(b.values);
            return va.empty() || std::memcmp(va.data(), vb.data(), va.size() * sizeof(V)) == 0;
        },
        a.values);
}

/// Bitwise equality of two columns: their values and their list offsets.
inline bool same_bits(const cloud::Column& a, const cloud::Column& b) {
    return a.offsets == b.offsets && same_value_bits(a, b);
}

}  // namespace tframe::test
