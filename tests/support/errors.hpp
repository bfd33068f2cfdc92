// tests/support/errors.hpp - the message of an expected exception, and a substring check.
#pragma once

#include <gtest/gtest.h>

#include <exception>
#include <string>

namespace tframe::test {

/// Runs f, which must throw E, and returns its message. Another exception gives
/// "wrong exception type: <its message>", and no exception gives "no exception", so a
/// comparison with the expected message fails and shows what happened instead.
template <class E, class F>
std::string error_of(F&& f) {
    try {
        f();
    } catch (const E& e) {
        return e.what();
    } catch (const std::exception& e) {
        return std::string("wrong exception type: ") + e.what();
    }
    return "no exception";
}

}  // namespace tframe::test

/// EXPECT that `part` occurs in `text`; the message shows the whole text.
#define EXPECT_CONTAINS(text, part) EXPECT_NE(std::string(text).find(part), std::string::npos) << (text)
