// tests/support/cli.hpp - running the `tframe` tool from a test and reading the CSV
// tables it writes (the command-line suites share these).
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <istream>
#include <sstream>
#include <string>
#include <vector>

namespace tframe::test {

struct ToolRun {
    int code;            ///< the exit code, or -1 when killed by a signal
    std::string output;  ///< what the command printed (as the command line redirects it)
};

/// Runs a shell command line and returns its exit code and its standard output.
inline ToolRun run_command_line(const std::string& cmd) {
    FILE* p = popen(cmd.c_str(), "r");
    if (p == nullptr) return {-1, "popen failed"};
    std::string out;
    char buf[4096];
    while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
    const int status = pclose(p);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

/// The numbers of a CSV table, row by row; its first line goes to `header`.
inline std::vector<std::vector<double>> csv_rows(std::istream& in, std::string& header) {
    std::getline(in, header);
    std::vector<std::vector<double>> rows;
    std::string line;
    while (std::getline(in, line)) {
        std::vector<double> row;
        std::istringstream ls(line);
        std::string cell;
        while (std::getline(ls, cell, ',')) row.push_back(std::stod(cell));
        rows.push_back(row);
    }
    return rows;
}

}  // namespace tframe::test
