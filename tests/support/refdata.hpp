// tests/support/refdata.hpp - reads the Chrono reference vectors (tests/data/chrono,
// documented in its README.md) by column name.
#pragma once

#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "tframe/tframe.hpp"

namespace tframe::test {

class RefTable {
public:
    explicit RefTable(const std::string& file) {
        const std::string path = std::string(TFRAME_REFDATA_DIR) + "/" + file;
        std::ifstream in(path);
        if (!in) throw std::runtime_error("cannot open reference file " + path);
        std::string line;
        std::getline(in, line);
        names_ = split(line);
        for (std::size_t i = 0; i < names_.size(); ++i) index_[names_[i]] = i;
        while (std::getline(in, line)) {
            if (line.empty()) continue;
            auto cells = split(line);
            if (cells.size() != names_.size())
                throw std::runtime_error(path + ": row " + std::to_string(rows_.size() + 2) + " has " +
                                         std::to_string(cells.size()) + " cells, header has " +
                                         std::to_string(names_.size()));
            rows_.push_back(std::move(cells));
        }
    }

    std::size_t rows() const { return rows_.size(); }
    const std::vector<std::string>& columns() const { return names_; }
    bool has(const std::string& column) const { return index_.count(column) != 0; }

    const std::string& text(std::size_t row, const std::string& column) const {
        auto it = index_.find(column);
        if (it == index_.end()) throw std::runtime_error("no column " + column);
        return rows_.at(row).at(it->second);
    }
    double num(std::size_t row, const std::string& column) const { return std::stod(text(row, column)); }

    Vec3<double> vec3(std::size_t row, const std::string& prefix) const {
        return {num(row, prefix + "_x"), num(row, prefix + "_y"), num(row, prefix + "_z")};
    }
    Quat<double> quat(std::size_t row, const std::string& prefix) const {
        return {num(row, prefix + "_w"), num(row, prefix + "_x"), num(row, prefix + "_y"), num(row, prefix + "_z")};
    }
    Mat3<double> mat3(std::size_t row, const std::string& prefix) const {
        Mat3<double> m;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) m(i, j) = num(row, prefix + "_" + std::to_string(i) + std::to_string(j));
        return m;
    }

    /// An IN block (README: the arguments of SetPos, SetRot, SetPosDt, SetAngVelLocal,
    /// SetPosDt2, SetAngAccLocal), converted to T.
    template <class T>
    MovingFrame<T> in_frame(std::size_t row, const std::string& p) const {
        return MovingFrame<T>(vec3(row, p + "_pos").cast<T>(), quat(row, p + "_rot").cast<T>(),
                              vec3(row, p + "_posdt").cast<T>(), vec3(row, p + "_angvel_loc").cast<T>(),
                              vec3(row, p + "_posdt2").cast<T>(), vec3(row, p + "_angacc_loc").cast<T>());
    }

    /// Where a failure happened: "frames_compose.csv case 17 (random)".
    std::string where(std::size_t row) const {
        std::string s = "row " + std::to_string(row);
        if (has("case")) s += " case " + text(row, "case");
        if (has("tag")) s += " (" + text(row, "tag") + ")";
        return s;
    }

private:
    static std::vector<std::string> split(const std::string& line) {
        std::vector<std::string> out;
        std::stringstream ss(line);
        std::string cell;
        while (std::getline(ss, cell, ',')) out.push_back(cell);
        return out;
    }

    std::vector<std::string> names_;
    std::map<std::string, std::size_t> index_;
    std::vector<std::vector<std::string>> rows_;
};

}  // namespace tframe::test
