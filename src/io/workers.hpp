#pragma once
// The toolkit's one worker pool: items 0..count-1 shared out to threads, for
// files, pages and the files a sheet is written to.
#include <cstddef>
#include <functional>

namespace chromatag::io {

// The threads `threads` asks for (0: one a core), never more than `items`.
std::size_t worker_count(int threads, std::size_t items);

// The threads each item gets when items with parts of their own (files
// with pages) share `threads`: several items go side by side, one a thread,
// and a lone item has them all.
int threads_each(int threads, std::size_t items);

// A thread's work: item i.
using Work = std::function<void(std::size_t i)>;

// Each thread asks `make_worker` once for its work (so that it can own,
// say, a detector) and takes items in turn; the calling thread is one of
// them. The first exception stops the others after their current item and
// is rethrown here.
void on_workers(std::size_t count, int threads, const std::function<Work()>& make_worker);

}  // namespace chromatag::io
