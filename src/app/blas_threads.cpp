// The BLAS thread count (see blas_threads.hpp).
#include "blas_threads.hpp"

#include <dlfcn.h>

namespace gearopt::app {

void use_single_threaded_blas() {
    using SetThreads = void (*)(int);
    // OpenBLAS's own call; the reference BLAS and a serial OpenBLAS have none or ignore it.
    const auto set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
    if (set) set(1);
}

}  // namespace gearopt::app
