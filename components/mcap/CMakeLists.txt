# dtr::mcap: MCAP writer and (recovering) reader, zstd and lz4 chunk compression, CRC32.
# Written from the MCAP specification (https://mcap.dev/spec); no third-party MCAP code.
find_package(PkgConfig REQUIRED)
pkg_check_modules(DTR_ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(DTR_LZ4 REQUIRED IMPORTED_TARGET liblz4)
find_package(ZLIB REQUIRED)  # CRC-32 (crc32.cpp)

dtr_add_library(mcap
  SOURCES src/crc32.cpp src/compression.cpp src/mcap_writer.cpp src/mcap_reader.cpp src/recording_set.cpp
  PRIVATE_DEPS PkgConfig::DTR_ZSTD PkgConfig::DTR_LZ4 ZLIB::ZLIB)
