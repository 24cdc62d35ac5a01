// A file manifest: the sizes and SHA-256 digests of a directory's files, as one JSON file written
// after them, so that a reader finds a file cut short or altered before it parses a byte of it.
// Checkpoints carry one (files.json, covey/policy/checkpoint_files.h).
//
//   {"format": 1, "files": {"learner.pt": {"bytes": 214010, "sha256": "<64 hex digits>"}, ...}}
#pragma once

#include <string>
#include <vector>

namespace covey {

// Writes dir/manifest_name (atomically) for dir's files `names`; std::runtime_error naming a file
// that cannot be read or the manifest when it cannot be written.
void write_file_manifest(const std::string& dir, const std::vector<std::string>& names, const std::string& manifest_name);

// Checks that each of `names` is listed in dir/manifest_name and is the file it records.
// InputError when it is not, or when the manifest is not one (cut short, another format, a field
// of the wrong type, a digest that is not 64 lowercase hex digits), naming the file as `label`
// + " " + path ("checkpoint file runs/x/checkpoints/000000001000/learner.pt is truncated: ...")
// or the manifest's field. The manifest itself must exist (the caller decides what its absence
// means).
void verify_file_manifest(const std::string& dir, const std::vector<std::string>& names, const std::string& manifest_name,
                          const std::string& label);

}  // namespace covey
