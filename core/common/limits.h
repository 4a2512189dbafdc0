// Plateau — the limits on what the program accepts, stated in one place. Every reader and
// command enforces them with an error that names the option, key or file and the limit
// (README, "Limits"; docs/design.md, "Limits and failures").
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace plateau::limits {

/// Scene documents (files, presets and --set values): bytes and nesting depth. A scene is a
/// few kilobytes nested four levels deep; the depth limit keeps every recursive walk of the
/// document (serialisation, comparison, destruction) far from the stack's end.
inline constexpr std::size_t kMaxJsonBytes = 16u << 20;
inline constexpr int kMaxJsonDepth = 64;

/// Image sizes: each side, and the pixel count of one image (renders, thickness maps).
inline constexpr int kMaxImageSide = 16384;
inline constexpr double kMaxImagePixels = 100e6;

/// Positions in scene files (camera, cluster placement, look-at points): |x| ≤ this. Rays are
/// traced in single precision; far beyond this nothing but the environment is visible anyway.
inline constexpr double kMaxCoordinate = 1e9;

/// Meshes (OFF files): vertices, faces, vertices of one polygon, body numbers.
inline constexpr long kMaxMeshVertices = 100'000'000;
inline constexpr long kMaxMeshFaces = 100'000'000;
inline constexpr long kMaxPolygonVertices = 1'000'000;
inline constexpr long kMaxBodyIndex = 1'000'000;

/// Rendering: samples per pixel, hits kept per ray, frames of a sequence.
inline constexpr int kMaxSamplesPerPixel = 65536;
inline constexpr int kMaxHitsPerRay = 65536;
inline constexpr int kMaxFrames = 100000;

/// Chart samples (thicknesses) and the values of any START:STOP:STEP range.
inline constexpr std::size_t kMaxChartThicknesses = 200000;
inline constexpr double kMaxRangeValues = 1e8;

/// Output file names: the bytes of the last path component. The temporary file written first
/// is ".NAME.tmp-PID-N.EXT", up to 32 bytes longer, and must fit the file systems' 255.
inline constexpr std::size_t kMaxFileNameBytes = 255 - 32;

/// The memory this process may still allocate: the kernel's MemAvailable (Linux), bounded by
/// RLIMIT_AS and RLIMIT_DATA when set; 0 when unknown.
std::uint64_t available_memory_bytes();

/// Throws plateau::Error "WHAT needs N GB of memory, but only M GB are available" when `bytes`
/// exceeds what is available (nothing is checked when that is unknown).
void check_memory(double bytes, const std::string& what);

/// This process's resident memory now (Linux: /proc/self/statm), and the most it has held
/// (getrusage's ru_maxrss); 0 when unknown.
std::uint64_t resident_bytes();
std::uint64_t peak_resident_bytes();

/// "1.25 GB"
std::string format_bytes(double bytes);

}  // namespace plateau::limits
