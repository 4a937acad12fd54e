#pragma once
// A per-thread cache of the kernel thread id behind syscall(SYS_gettid), for Fast DDS.
//
// Why: Debian builds Fast DDS 2.9.1 without NDEBUG, which compiles the SHOULD_DEBUG_LINUX checks
// of rtps/reader/WriterProxy.cpp in: each WriterProxy member asserts that the calling thread
// holds its reader's mutex, comparing the mutex's owner with syscall(__NR_gettid). A received
// data sample passes through eight of them on the receive thread: eight system calls per sample,
// about 2,600 a step in a 100-turbine lock-step run (docs/protocol.md, "QoS").
//
// How: thread_id_cache.cpp defines syscall() in every program that uses the Fast DDS adapter
// (fast_bus.cpp calls thread_id_cache_in_use(), which links it in). The dynamic linker resolves
// libfastrtps's call to it before libc's, and so the calls of the other libraries that ask for
// the thread id this way, less often (Cyclone DDS's ddsrt_gettid, spdlog). SYS_gettid is
// answered from a thread_local, filled by the thread's first call; every other number goes to
// libc's syscall() unchanged, with its result and errno. The answer is the one the kernel gives;
// only the system call is saved.
//
// Processes: a fork() child's one thread has a new id, so pthread_atfork clears its cache. The
// children that skip the atfork handlers (vfork, _Fork, clone or SYS_fork through syscall())
// would keep the parent thread's id, and a vfork child would even write into the parent's
// cache: the project makes none (fork + exec, and posix_spawn, whose child never calls syscall()).
#include <cstdint>

namespace farm::transport::detail {

// True if syscall() resolves to the cache in this process (the executable exports it): what
// makes the Fast DDS adapter link the cache in, and what its tests check.
bool thread_id_cache_in_use();

// How many SYS_gettid calls the cache has answered in this process.
std::uint64_t thread_id_cache_answers();

}  // namespace farm::transport::detail
