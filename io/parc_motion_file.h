// PARC's "ms" motion file (parc/README.md): a pickle dict {motion_data, terrain_data,
// misc_data}, each value the bytes of a nested pickle of a dict (or None).
#pragma once

#include <optional>
#include <string>

#include "io/motion_file.h"
#include "io/pickle_value.h"

namespace motionopt {

MotionFile read_parc_motion_file(const std::string& path, const Model& model);
void write_parc_motion_file(const std::string& path, const MotionFile& file, const Model& model,
                            const WriteOptions& options = {});

// The outer dict with decoded sections, as JSON holds them: {motion_data: dict,
// terrain_data: dict | None, misc_data: dict | None}. Arrays are numpy arrays here; the
// parser also accepts nested lists (JSON), converted to float32.
PickleValue parc_sections_from_motion_file(const MotionFile& file, const Model& model);
MotionFile motion_file_from_parc_sections(const PickleValue& sections, const Model& model,
                                          const std::string& what);

// The ms bytes from sections (each section pickled into bytes) and back.
std::string parc_ms_bytes_from_sections(const PickleValue& sections);
PickleValue parc_sections_from_ms_bytes(const std::string& data, const std::string& what);
// Same from the outer pickle already parsed (read_motion_file parses it once to detect the
// format).
PickleValue parc_sections_from_ms_root(const PickleValue& root, const std::string& what);

// The heightfield of a terrain_data section (hf, min_point, dx, optional hf_maxmin; arrays
// or nested lists, read as float32 like the rest of the file); nullopt for None. Throws
// std::invalid_argument naming `what` and the field.
std::optional<Heightfield> heightfield_from_terrain_data(const PickleValue& terrain_data,
                                                         const std::string& what);

// True when a top-level pickle dict has the ms keys.
bool is_parc_ms_root(const PickleValue& root);

}  // namespace motionopt
