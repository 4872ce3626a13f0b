// OpenVDB's reader runs in a child process; what it found comes back as bytes (ByteWriter below)
// that the parent checks as untrusted input before building VdbContents. OpenVDB's headers are
// heavy: this is the only file that includes them.
#include "assets/vdb_import.h"

#include <openvdb/io/Stream.h>
#include <openvdb/openvdb.h>
#include <openvdb/tools/LevelSetUtil.h>

#include <cmath>
#include <cstring>
#include <mutex>
#include <sstream>

#include "core/file_io.h"
#include "core/isolated_call.h"

namespace hybrid {
namespace {

constexpr char kMagic[8] = {'h', 'y', 'b', 'v', 'd', 'b', '0', '2'};
constexpr size_t kMaxGrids = 4096, kMaxName = 4096;

struct ByteWriter {
  std::string bytes;
  template <class T>
  void put(const T& v) {
    bytes.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void put(const std::string& s) {
    put(uint32_t(s.size()));
    bytes += s;
  }
};

struct ByteReader {
  const char* at;
  size_t left;
  template <class T>
  bool get(T& v) {
    if (left < sizeof v) return false;
    std::memcpy(&v, at, sizeof v);
    at += sizeof v, left -= sizeof v;
    return true;
  }
  bool get(std::string& s) {
    uint32_t n;
    if (!get(n) || n > kMaxName || n > left) return false;
    s.assign(at, n);
    at += n, left -= n;
    return true;
  }
};

void putInfo(ByteWriter& w, const VdbGridInfo& g) {
  w.put(g.name), w.put(g.valueType), w.put(g.gridClass);
  w.put(g.voxelSize), w.put(g.indexToWorld), w.put(uint8_t(g.linear)), w.put(uint8_t(g.savedAsHalf)), w.put(g.activeVoxels);
  w.put(g.indexMin), w.put(g.indexMax);
}

bool getInfo(ByteReader& r, VdbGridInfo& g) {
  uint8_t linear = 0, half = 0;
  bool ok = r.get(g.name) && r.get(g.valueType) && r.get(g.gridClass) && r.get(g.voxelSize) && r.get(g.indexToWorld) &&
            r.get(linear) && r.get(half) && r.get(g.activeVoxels) && r.get(g.indexMin) && r.get(g.indexMax);
  g.linear = linear != 0, g.savedAsHalf = half != 0;
  return ok;
}

VdbGridInfo describe(const openvdb::GridBase& grid) {
  VdbGridInfo g;
  g.name = grid.getName();
  g.valueType = grid.valueType();
  g.gridClass = openvdb::GridBase::gridClassToString(grid.getGridClass());
  g.savedAsHalf = grid.saveFloatAsHalf();
  const openvdb::math::Transform& xf = grid.transform();
  openvdb::Vec3d vs = xf.voxelSize();
  g.voxelSize = glm::dvec3(vs.x(), vs.y(), vs.z());
  g.linear = xf.isLinear();
  if (g.linear) {
    openvdb::Mat4d m = xf.baseMap()->getAffineMap()->getMat4();  // row vectors: world = index * m
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) g.indexToWorld[i][j] = m(i, j);  // so column i of GLM's is row i of m
  }
  g.activeVoxels = grid.activeVoxelCount();
  openvdb::CoordBBox box = grid.evalActiveVoxelBoundingBox();
  if (!box.empty()) {
    g.indexMin = glm::ivec3(box.min().x(), box.min().y(), box.min().z());
    g.indexMax = glm::ivec3(box.max().x(), box.max().y(), box.max().z());
  }
  return g;
}

// The float grid's leaves, active tiles split into leaves first (after checking what they expand to).
Expected<VdbGrid> extract(openvdb::FloatGrid& grid, const VdbGridInfo& info) {
  const std::string where = "grid '" + info.name + "'";
  if (!info.linear) return Error{"", where, "has a non-linear transform (frustum or other), which is not supported"};
  openvdb::FloatTree& tree = grid.tree();
  uint64_t tileVoxels = tree.activeVoxelCount() - tree.activeLeafVoxelCount();
  uint64_t leaves = tree.leafCount() + tileVoxels / 512;
  if (leaves > kVdbMaxLeaves)
    return Error{"", where, "expands to " + std::to_string(leaves) + " bricks of 8^3 voxels, more than the " +
                                std::to_string(kVdbMaxLeaves) + " allowed"};
  tree.voxelizeActiveTiles(/*threaded=*/false);
  VdbGrid out;
  out.info = info;
  out.background = tree.background();
  if (!std::isfinite(out.background)) return Error{"", where, "its background value is not a finite number"};
  out.minValue = INFINITY, out.maxValue = -INFINITY;
  out.leaves.reserve(tree.leafCount());
  for (auto leaf = tree.cbeginLeaf(); leaf; ++leaf) {
    VdbLeaf l;
    openvdb::Coord o = leaf->origin();
    l.origin = glm::ivec3(o.x(), o.y(), o.z());
    const openvdb::util::NodeMask<3>& mask = leaf->getValueMask();
    for (int w = 0; w < 8; ++w) l.active[w] = mask.template getWord<uint64_t>(w);
    for (int n = 0; n < 512; ++n) {
      float v = leaf->getValue(openvdb::Index(n));
      bool active = (l.active[n >> 6] >> (n & 63)) & 1;
      if (!std::isfinite(v)) {
        if (active) {
          openvdb::Coord c = leaf->offsetToGlobalCoord(openvdb::Index(n));
          return Error{"", where, "voxel (" + std::to_string(c.x()) + ", " + std::to_string(c.y()) + ", " +
                                      std::to_string(c.z()) + ") is not a finite number"};
        }
        v = out.background;  // an inactive value is only ever blended in by filtering
      }
      if (active) out.minValue = std::min(out.minValue, v), out.maxValue = std::max(out.maxValue, v);
      l.values[n] = v;
    }
    out.leaves.push_back(l);
  }
  if (out.leaves.empty()) out.minValue = out.maxValue = out.background;
  return out;
}

// In the child: OpenVDB reads the bytes; the grids' descriptions, and the one asked for, go back.
Expected<std::string> readInChild(const uint8_t* data, size_t size, const std::optional<std::string>& gridName,
                                  bool asDensity) {
  ByteWriter w;
  w.bytes.append(kMagic, sizeof kMagic);
  try {
    std::istringstream in(std::string(reinterpret_cast<const char*>(data), size), std::ios::binary);
    openvdb::io::Stream stream(in, /*delayLoad=*/false);
    openvdb::GridPtrVecPtr grids = stream.getGrids();
    // OpenVDB does not check every read: a file cut short can load with made-up values.
    if (in.fail()) return Error{"", "", "is truncated (OpenVDB read past its end)"};
    if (!grids || grids->empty()) return Error{"", "", "holds no grids"};
    if (grids->size() > kMaxGrids) return Error{"", "", "holds more than " + std::to_string(kMaxGrids) + " grids"};
    std::vector<VdbGridInfo> infos;
    for (const openvdb::GridBase::Ptr& g : *grids) infos.push_back(describe(*g));
    w.put(uint32_t(infos.size()));
    for (const VdbGridInfo& g : infos) putInfo(w, g);
    if (!gridName) {
      w.put(uint8_t(0));
      return std::move(w.bytes);
    }
    size_t pick = infos.size();
    for (size_t i = 0; i < infos.size() && pick == infos.size(); ++i)
      if (gridName->empty() ? (infos[i].valueType == "float") : infos[i].name == *gridName)
        pick = i;
    if (pick == infos.size() && gridName->empty()) {  // none to load: the description is the answer
      w.put(uint8_t(0));
      return std::move(w.bytes);
    }
    if (pick == infos.size()) {
      std::string names;
      for (const VdbGridInfo& g : infos) names += (names.empty() ? "'" : ", '") + g.name + "' (" + g.valueType + ")";
      return Error{"", "", "has no grid named '" + *gridName + "'; its grids: " + names};
    }
    openvdb::FloatGrid::Ptr grid = openvdb::gridPtrCast<openvdb::FloatGrid>((*grids)[pick]);
    if (!grid)
      return Error{"", "grid '" + infos[pick].name + "'",
                   "holds " + infos[pick].valueType + " values; only float grids can be loaded"};
    bool fromLevelSet = asDensity && grid->getGridClass() == openvdb::GRID_LEVEL_SET;
    if (fromLevelSet) openvdb::tools::sdfToFogVolume(*grid);
    auto loaded = extract(*grid, infos[pick]);
    if (!loaded) return loaded.error();
    w.put(uint8_t(fromLevelSet ? 2 : 1));
    w.put(uint32_t(pick)), w.put(loaded->background), w.put(loaded->minValue), w.put(loaded->maxValue);
    w.put(uint64_t(loaded->leaves.size()));
    for (const VdbLeaf& l : loaded->leaves) w.put(l.origin), w.put(l.active), w.put(l.values);
  } catch (const openvdb::Exception& e) {
    return Error{"", "", std::string("OpenVDB cannot read it: ") + e.what()};
  } catch (const std::bad_alloc&) {
    return Error{"", "", "OpenVDB ran out of memory reading it (a corrupt size in the file?)"};
  }
  return std::move(w.bytes);
}

// In the parent: the child's bytes are untrusted input too.
Expected<VdbContents> decode(const std::string& bytes, const std::string& name) {
  auto bad = [&](const std::string& what) { return Error{name, "", "the reader's result is malformed: " + what}; };
  ByteReader r{bytes.data(), bytes.size()};
  char magic[sizeof kMagic];
  if (!r.get(magic) || std::memcmp(magic, kMagic, sizeof kMagic) != 0) return bad("no header");
  uint32_t count;
  if (!r.get(count) || count == 0 || count > kMaxGrids) return bad("grid count");
  VdbContents c;
  c.grids.resize(count);
  for (VdbGridInfo& g : c.grids)
    if (!getInfo(r, g)) return bad("grid description");
  uint8_t hasGrid;
  if (!r.get(hasGrid)) return bad("truncated");
  if (hasGrid > 2) return bad("grid flag");
  if (hasGrid) {
    VdbGrid g;
    g.fromLevelSet = hasGrid == 2;
    uint32_t pick;
    uint64_t leaves;
    if (!r.get(pick) || pick >= count || !r.get(g.background) || !r.get(g.minValue) || !r.get(g.maxValue) || !r.get(leaves))
      return bad("grid header");
    constexpr size_t kLeafBytes = sizeof(glm::ivec3) + sizeof(VdbLeaf::active) + sizeof(VdbLeaf::values);
    if (leaves > kVdbMaxLeaves || leaves * kLeafBytes != r.left) return bad("leaf count");
    g.info = c.grids[pick];
    g.leaves.resize(leaves);
    for (VdbLeaf& l : g.leaves) {
      r.get(l.origin), r.get(l.active), r.get(l.values);
      if (l.origin.x % 8 || l.origin.y % 8 || l.origin.z % 8) return bad("leaf origin");
      for (float v : l.values)
        if (!std::isfinite(v)) return bad("non-finite value");
    }
    c.loaded = std::move(g);
  }
  return c;
}

}  // namespace

Expected<VdbContents> readVdbFromMemory(const uint8_t* data, size_t size, const std::string& name,
                                        const std::optional<std::string>& gridName, double seconds, bool asDensity) {
  if (size == 0) return Error{name, "", "is empty"};
  static std::once_flag registered;  // OpenVDB's type registry, once in the parent: each child inherits it
  std::call_once(registered, [] { openvdb::initialize(); });
  IsolationLimits limits;
  limits.addressSpaceBytes += 32 * uint64_t(size);  // decompressed grids are larger than their files
  limits.seconds = seconds > 0 ? seconds : 10 + double(size) / (4 << 20);
  auto bytes = runIsolated([&] { return readInChild(data, size, gridName, asDensity); }, limits);
  if (!bytes) {
    Error e = bytes.error();
    e.file = name;
    if (e.what.rfind("crashed", 0) == 0 || e.what.rfind("did not", 0) == 0 || e.what.rfind("failed", 0) == 0 ||
        e.what.rfind("gave", 0) == 0)
      e.what = "OpenVDB's reader " + e.what;
    return e;
  }
  return decode(*bytes, name);
}

Expected<VdbContents> readVdb(const std::string& path, const std::optional<std::string>& gridName, bool asDensity) {
  auto data = readBinaryFile(path);
  if (!data) return data.error();
  return readVdbFromMemory(data->data(), data->size(), path, gridName, 0, asDensity);
}

}  // namespace hybrid
