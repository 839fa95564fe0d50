#include "io/terrain_file.h"

#include "io/json_motion_file.h"
#include "io/mimickit_file.h"
#include "io/motion_file.h"
#include "io/parc_motion_file.h"
#include "io/pickle_reader.h"

namespace motionopt {

std::optional<Heightfield> read_terrain_data(const std::string& path) {
  const std::string data = read_file_bytes(path);
  if (is_json_file(path, data)) return terrain_data_from_json(data, path);
  const PickleValue root = read_pickle(data, path);
  if (is_mimickit_root(root)) return std::nullopt;
  // Throws for a pickle that is not an ms file either.
  const PickleValue sections = parc_sections_from_ms_root(root, path);
  return heightfield_from_terrain_data(*sections.find("terrain_data"), path);
}

}  // namespace motionopt
