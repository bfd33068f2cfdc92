// tests/support/errors.hpp - the message of an expected exception, and a substring check.
#pragma once

#include <gtest/gtest.h>

#include <exception>
#include <string>

#include "tframe/error.hpp"

namespace tframe::test {

/// The message of an exception as a test compares it: a tframe::Error's without its
/// "tframe: " (docs/errors.md), which must occur once (a message quoting another error
/// quotes it without), so "tframe: rig: tframe: x" gives "prefix twice: …".
inline std::string message_text(const std::exception& e) {
    const auto* t = dynamic_cast<const tframe::Error*>(&e);
    if (!t) return e.what();
    const std::string m = t->message();
    if (m.find("tframe: ") != std::string::npos) return "prefix twice: " + std::string(e.what());
    return m;
}

/// Runs f, which must throw E, and returns its message (message_text). Another
/// exception gives "wrong exception type: <its message>", and no exception gives "no
/// exception", so a comparison with the expected message fails and shows what happened
/// instead.
template <class E, class F>
std::string error_of(F&& f) {
    try {
        f();
    } catch (const E& e) {
        return message_text(e);
    } catch (const std::exception& e) {
        return std::string("wrong exception type: ") + e.what();
    }
    return "no exception";
}

}  // namespace tframe::test

/// EXPECT that `part` occurs in `text`; the message shows the whole text.
#define EXPECT_CONTAINS(text, part) EXPECT_NE(std::string(text).find(part), std::string::npos) << (text)
