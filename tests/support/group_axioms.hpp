// tests/support/group_axioms.hpp - the group axioms of the T algebra (paper §3) for any
// type that has them: single frames, moving frames and batches of either. One checker,
// instantiated per type and scalar (tests/group_axioms_test.cpp), so that every kind of
// frame is held to the same rules:
//
//   identity:       a >> I = I >> a = a,   a << I = a
//   inverse:        a >> !a = !a >> a = a << a = I,   !!a = a
//   associativity:  (a >> b) >> c = a >> (b >> c)
//   products:       !(a >> b) = !b >> !a
//   shift:          a << b = a >> !b,   (a >> b) << b = a
//
// G() is the identity (a batch: size() identities), G(x) materializes an expression,
// and approx_equal(x, y, tol) compares (q and −q the same rotation).
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "tframe/approx.hpp"
#include "tframe/batch.hpp"

namespace tframe::test {

template <class G>
struct GroupAxioms {
    using T = typename G::Scalar;
    G id;
    T tol;

    /// Each axiom on (a, b, c); `at` says which case failed.
    void check(const G& a, const G& b, const G& c, const std::string& at) const {
        const auto eq = [&](const G& x, const G& y, const char* what) {
            EXPECT_TRUE(approx_equal(x, y, tol)) << at << ": " << what;
        };
        eq(G(a >> id), a, "a >> I = a");
        eq(G(id >> a), a, "I >> a = a");
        eq(G(a << id), a, "a << I = a");
        eq(G(a >> !a), id, "a >> !a = I");
        eq(G(!a >> a), id, "!a >> a = I");
        eq(G(a << a), id, "a << a = I");
        eq(G(!G(!a)), a, "!!a = a");
        eq(G(id << a), G(!a), "I << a = !a");
        eq(G(G(a >> b) >> c), G(a >> G(b >> c)), "(a >> b) >> c = a >> (b >> c)");
        eq(G(!G(a >> b)), G(G(!b) >> G(!a)), "!(a >> b) = !b >> !a");
        eq(G(a << b), G(a >> G(!b)), "a << b = a >> !b");
        eq(G(G(a >> b) << b), a, "(a >> b) << b = a");
    }

    /// The check must be able to fail: a >> b differs from b >> a for random frames.
    bool commutes(const G& a, const G& b) const { return approx_equal(G(a >> b), G(b >> a), T(1e-3)); }
};

}  // namespace tframe::test
