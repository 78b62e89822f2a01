// The process's worker threads, started once and kept: the parallel loops of a load (the images'
// decode, the tangents' halves, the mip chains' row bands) hand their items to them instead of
// starting threads of their own. Starting a thread is not free and can wait a long time: glibc's
// pthread_create waits for a dlopen that another thread is in (the thread's TLS is set up under
// the loader's lock), and `wrinkle render` builds its scene while the main thread loads the Vulkan
// driver and LLVM, ~30-60 ms of relocation here. Workers started before that load are not held up.
#pragma once

#include <cstddef>
#include <functional>

namespace wrinkle {

/// Starts the workers, one per core but one, if they are not running yet (forEachInParallel starts
/// them otherwise). Call it before a thread of the process starts a large dlopen.
void startWorkers();

/// How many threads forEachInParallel can run items on at once: the caller and the workers.
std::size_t parallelThreads();

/// Runs task(i) once for each i in [0, count): on this thread and on the workers that are free,
/// each item on one thread, in no given order. Returns when every item has run. Callers on several
/// threads, and calls from inside a task, are served at once (the caller runs items itself, so it
/// never waits for a worker that is busy elsewhere). The first exception a task throws is rethrown
/// here once all the items that started have ended; the items not yet started are then skipped.
void forEachInParallel(std::size_t count, const std::function<void(std::size_t)>& task);

}  // namespace wrinkle
