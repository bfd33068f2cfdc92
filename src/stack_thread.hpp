// src/stack_thread.hpp - f() on a thread of its own with a stack of a given size, for
// libraries that recurse once per level of their input (TinyXML, urdfdom): what they need
// is then the same whatever the caller's stack (a Python thread under
// threading.stack_size(512 KiB), a TBB worker, a small pthread). The stack is reserved
// address space; only the pages the work touches are committed.
#pragma once

#include <pthread.h>

#include <cstddef>
#include <cstring>
#include <exception>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

namespace tframe::detail {

/// The thread could not be started (pthread_create's error: too many threads, no memory).
class StackThreadError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// f()'s result, computed on a new thread with `stack_bytes` of stack, which the caller
/// waits for; an exception f() throws is thrown here, on the caller's thread.
template <class F>
std::invoke_result_t<F&> run_with_stack(std::size_t stack_bytes, F&& f) {
    using R = std::invoke_result_t<F&>;
    struct Job {
        F& f;
        std::optional<R> result;
        std::exception_ptr error;
    } job{f, std::nullopt, nullptr};
    void* (*const body)(void*) = [](void* p) -> void* {
        Job& j = *static_cast<Job*>(p);
        try {
            j.result.emplace(j.f());
        } catch (...) {
            j.error = std::current_exception();
        }
        return nullptr;
    };
    pthread_attr_t attr;
    int e = pthread_attr_init(&attr);
    if (e != 0) throw StackThreadError(std::string("cannot start a thread: ") + std::strerror(e));
    e = pthread_attr_setstacksize(&attr, stack_bytes);
    pthread_t thread;
    if (e == 0) e = pthread_create(&thread, &attr, body, &job);
    pthread_attr_destroy(&attr);
    if (e != 0)
        throw StackThreadError("cannot start a thread of " + std::to_string(stack_bytes >> 20) +
                               " MiB of stack: " + std::strerror(e));
    pthread_join(thread, nullptr);
    if (job.error) std::rethrow_exception(job.error);
    return std::move(*job.result);
}

}  // namespace tframe::detail
