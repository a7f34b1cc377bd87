// The BLAS thread count, set once by the application (the library leaves process-wide settings alone).
#pragma once

namespace gearopt::app {

/// gearopt factorizes the two gears' FE models in two threads of its own (contact::build_mesh_model), and
/// the library expects each factorization to run a single-threaded BLAS; a multithreaded BLAS (OpenBLAS
/// pthread) would start its own threads inside each and oversubscribe the cores. Asks the BLAS for one
/// thread where it offers the call (looked up at run time, so a BLAS without threads works the same).
/// Call once at the start of main, before any FE work.
void use_single_threaded_blas();

}  // namespace gearopt::app
