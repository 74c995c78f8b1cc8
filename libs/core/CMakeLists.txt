# abcirl::core: errors, number formatting, CSV reading, atomic file output, folder locks,
# compressed files (zstd), ownership records, a parallel loop, path names, temporary folders,
# version.
abcirl_add_library(core
  SOURCES src/atomic_file.cpp src/compressed_file.cpp src/csv.cpp src/error.cpp src/folder_lock.cpp
          src/format.cpp src/hash.cpp src/interrupt.cpp src/ownership.cpp src/parallel.cpp
          src/path_name.cpp src/temporary_folder.cpp
          ${ABCIRL_VERSION_SOURCE}
  PRIVATE PkgConfig::ZSTD Threads::Threads)
add_dependencies(abcirl_core abcirl_source_fingerprint)
