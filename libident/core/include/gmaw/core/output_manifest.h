#pragma once
// The manifest of an output folder that one run fills with several files
// (gmaw-pipeline's out/): manifest.json, written last, names every file of
// the run with its sha256, so that the folder is known to hold one whole
// run and a reader can tell a mixed set from it.
//
//   { "schema": "gmaw-manifest/1", "state": "complete",
//     "files": { "design.json": "<sha256>", "model.json": "<sha256>", ... } }
//
// A run commits its files in three steps: manifest.json first says
// "state": "committing" (with the new files' hashes), then the files are
// renamed into place, then manifest.json says "complete". Interrupted
// anywhere (a kill -9 between two renames), the folder says so: a reader
// finds "committing", or a file whose hash is not the manifest's.

#include <map>
#include <string>

namespace gmaw {

inline constexpr char kManifestFileName[] = "manifest.json";

// Writes `folder`/manifest.json atomically: `files` maps each file's name
// (relative to the folder) to its sha256; `complete` false writes the
// "committing" state.
void WriteOutputManifest(const std::string& folder, const std::map<std::string, std::string>& files,
                         bool complete);

// Checks a file that a reader is about to use: when a manifest.json lies
// beside it, the manifest must say "complete" and list the file with its
// present sha256; throws UnusableResult naming the file and the mismatch
// otherwise ("a mixed set": the file is not from the run the folder's
// other files are from). A file with no manifest beside it is not checked.
void CheckAgainstOutputManifest(const std::string& path);

}  // namespace gmaw
