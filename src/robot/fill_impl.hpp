// src/robot/fill_impl.hpp - the fill of fill.hpp on a lane type S (a scalar, or an
// xsimd batch of W elements), included only by src/robot/fill_kernels.cpp.
//
// Lanes: element i of a register holds sample i0 + i; the formulas are those of
// detail/kinematics.hpp (qmul, rot_dt_from, rot_dtdt_from). The last n mod W samples
// are computed in one padded register (copied in, computed, the first n mod W copied
// out), so every sample goes through the same instructions.
#pragma once

#include <algorithm>
#include <cstddef>

#include "src/robot/fill.hpp"
#include "tframe/detail/batch_kernels.hpp"
#include "tframe/detail/kinematics.hpp"

namespace tframe::detail {
namespace {

/// Loads, stores and sin/cos of a lane type: Ops::width, load, store, sincos.
template <class T, class S, class Ops>
void fill_impl(const JointFill<T>& j, const T* q, const T* qd, const T* qdd, std::size_t n, T* const* o) {
    constexpr std::size_t W = Ops::width;
    const S mult(j.mult), off(j.off), half(T(0.5)), zero(T(0));
    const auto one = [&](const T* pq, const T* pqd, const T* pqdd, T* const* out, std::size_t at) {
        const S th = mult * Ops::load(pq + at) + off, thd = mult * Ops::load(pqd + at), thdd = mult * Ops::load(pqdd + at);
        const auto st = [&](std::size_t k, const S& v) { Ops::store(out[k] + at, v); };
        if (j.prismatic) {
            const S ax(j.axis_parent[0]), ay(j.axis_parent[1]), az(j.axis_parent[2]);
            st(layout::pos, S(j.r[0]) + th * ax), st(layout::pos + 1, S(j.r[1]) + th * ay),
                st(layout::pos + 2, S(j.r[2]) + th * az);
            for (std::size_t k = 0; k < 4; ++k) st(layout::rot + k, S(j.qo[k]));
            st(layout::vel, thd * ax), st(layout::vel + 1, thd * ay), st(layout::vel + 2, thd * az);
            st(layout::acc, thdd * ax), st(layout::acc + 1, thdd * ay), st(layout::acc + 2, thdd * az);
            for (std::size_t k = 0; k < 4; ++k) st(layout::rot_dt + k, zero), st(layout::rot_dtdt + k, zero);
            return;
        }
        S s, c;
        Ops::sincos(half * th, s, c);
        const V3<S> n3{S(j.axis[0]), S(j.axis[1]), S(j.axis[2])};
        const Q4<S> qq = qmul(Q4<S>{S(j.qo[0]), S(j.qo[1]), S(j.qo[2]), S(j.qo[3])}, Q4<S>{c, s * n3.x, s * n3.y, s * n3.z});
        if (!j.constants_there)
            for (std::size_t k = 0; k < 3; ++k)
                st(layout::pos + k, S(j.r[k])), st(layout::vel + k, zero), st(layout::acc + k, zero);
        st(layout::rot, qq.w), st(layout::rot + 1, qq.x), st(layout::rot + 2, qq.y), st(layout::rot + 3, qq.z);
        const auto st4 = [&](std::size_t k, const Q4<S>& v) { st(k, v.w), st(k + 1, v.x), st(k + 2, v.y), st(k + 3, v.z); };
        const auto st3 = [&](std::size_t k, const V3<S>& v) { st(k, v.x), st(k + 1, v.y), st(k + 2, v.z); };
        if (j.rates) {
            const V3<S> np{S(j.axis_parent[0]), S(j.axis_parent[1]), S(j.axis_parent[2])};
            st3(layout::rot_dt, thd * np), st3(layout::rot_dtdt, thdd * np);
        } else {
            const V3<S> w = thd * n3, a = thdd * n3;
            st4(layout::rot_dt, rot_dt_from(qq, w)), st4(layout::rot_dtdt, rot_dtdt_from(qq, w, a));
        }
    };
    std::size_t i = 0;
    for (; i + W <= n; i += W) one(q, qd, qdd, o, i);
    if (i < n) {  // the tail, padded to one register
        const std::size_t r = n - i;
        alignas(64) T in[3][W] = {};
        alignas(64) T res[21][W];
        T* outp[21];
        for (std::size_t k = 0; k < 21; ++k) outp[k] = res[k];
        std::copy(q + i, q + n, in[0]), std::copy(qd + i, qd + n, in[1]), std::copy(qdd + i, qdd + n, in[2]);
        one(in[0], in[1], in[2], outp, 0);
        for (std::size_t k = 0; k < 21; ++k) {
            const bool constant = k < layout::rot || (k >= layout::vel && k < layout::rot_dt) ||
                                  (k >= layout::acc && k < layout::rot_dtdt);
            const bool unused = j.rates && !j.prismatic && (k == layout::rot_dt + 3 || k == layout::rot_dtdt + 3);
            if (!(constant && j.constants_there && !j.prismatic) && !unused) std::copy(res[k], res[k] + r, o[k] + i);
        }
    }
}

}  // namespace
}  // namespace tframe::detail
