/* Preloaded into the tests of the sanitizer job (scripts/run-sanitizers.sh): dlclose does
 * nothing, so every shared object stays mapped until the process exits.
 *
 * LeakSanitizer looks for pointers to heap blocks in the data segments of the objects mapped at
 * exit. Mesa unloads its driver (swrast_dri.so, with libLLVM) when VTK closes the display, and
 * Open MPI unloads its components (mca_*.so) in MPI_Finalize; the blocks those objects still
 * pointed to were then reported as leaks, with stacks ending in "<unknown module>" that
 * scripts/lsan.supp cannot name. With the objects kept, those blocks are reachable again, and a
 * real leak in them has a stack that names its library. Plateau never unloads its own modules. */
int dlclose(void* handle) {
    (void)handle;
    return 0;
}
