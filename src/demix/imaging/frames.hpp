#pragma once
// Image sequences: the frames of a top-view recording, in time order, read as grey images.
#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace demix::imaging {

/// One frame of a sequence: its file and its time (s).
struct FrameRef {
  std::filesystem::path path;
  double time = 0.0;
};

/// The image files (.png, .jpg, .jpeg, .tif, .tiff, any case) of a folder, sorted by name, with
/// time = index / fps. Hidden files (a leading '.', e.g. half-written temporaries) are ignored.
/// Throws InputError if the folder is missing, holds no image or fps is not > 0.
std::vector<FrameRef> list_frames(const std::filesystem::path& dir, double fps);

/// Frames from a list file: one "PATH TIME" per line (TIME in s, increasing); blank lines and
/// lines starting with '#' are skipped; relative paths are relative to the list file's folder.
std::vector<FrameRef> read_frame_list(const std::filesystem::path& list_file);

/// True if the file name has one of the image extensions above.
bool is_image_file(const std::filesystem::path& p);

/// Reads a frame as a single-channel CV_32F image with values in [0, 1] (8-bit / 255, 16-bit /
/// 65535, float as is; colour converted to grey). Throws InputError naming the file if it cannot
/// be decoded.
cv::Mat read_grey(const std::filesystem::path& p);

/// Writes an image (format from the extension) atomically: encoded in memory, then written with
/// write_file_atomically (core/atomic_file.hpp). Throws InputError if it cannot be encoded,
/// FileError if the folder cannot be written.
void write_image_atomic(const std::filesystem::path& p, const cv::Mat& img);

}  // namespace demix::imaging
