#include "polydem/parallel/partition.hpp"

#include "polydem/core/error.hpp"
#include "polydem/simulation/settings.hpp"

#include <zoltan.h>

#include <string>

namespace polydem::parallel {

// Zoltan asks for the points through callbacks.
struct PartitionCallbacks {
  static int count(void* data, int* ierr) {
    *ierr = ZOLTAN_OK;
    return static_cast<int>(static_cast<Partition*>(data)->x_.size());
  }
  static void list(void* data, int /*gid_entries*/, int /*lid_entries*/, ZOLTAN_ID_PTR gids, ZOLTAN_ID_PTR lids,
                   int wdim, float* weights, int* ierr) {
    const Partition& p = *static_cast<Partition*>(data);
    for (std::size_t k = 0; k < p.x_.size(); ++k) {
      gids[k] = static_cast<ZOLTAN_ID_TYPE>(p.ids_[k]);
      lids[k] = static_cast<ZOLTAN_ID_TYPE>(k);
      if (wdim > 0) weights[k] = p.weight_.empty() ? 1.0f : p.weight_[k];
    }
    *ierr = ZOLTAN_OK;
  }
  static int dimensions(void*, int* ierr) {
    *ierr = ZOLTAN_OK;
    return 2;
  }
  static void points(void* data, int /*gid_entries*/, int /*lid_entries*/, int count, ZOLTAN_ID_PTR /*gids*/,
                     ZOLTAN_ID_PTR lids, int dims, double* xy, int* ierr) {
    const Partition& p = *static_cast<Partition*>(data);
    for (int k = 0; k < count; ++k) {
      const std::size_t i = lids[k];
      xy[dims * k] = p.x_[i];
      xy[dims * k + 1] = p.y_[i];
    }
    *ierr = ZOLTAN_OK;
  }
};

namespace {
void check(int rc, const char* what) {
  if (rc != ZOLTAN_OK && rc != ZOLTAN_WARN) throw SimulationError(std::string("Zoltan: ") + what + " failed");
}
}  // namespace

Partition::Partition(MPI_Comm comm) {
  static bool initialised = false;
  if (!initialised) {
    float version = 0.0f;
    check(Zoltan_Initialize(0, nullptr, &version), "Zoltan_Initialize");
    initialised = true;
  }
  MPI_Comm_size(comm, &ranks_);
  MPI_Comm_rank(comm, &rank_);
  zz_ = Zoltan_Create(comm);
  if (!zz_) throw SimulationError("Zoltan: Zoltan_Create failed");
  // Recursive coordinate bisection, cuts kept for owner() and near(); no
  // import or export lists (the particles move at the next list build).
  for (const auto& [key, value] : {std::pair{"DEBUG_LEVEL", "0"}, {"LB_METHOD", "RCB"}, {"NUM_GID_ENTRIES", "1"},
                                   {"NUM_LID_ENTRIES", "1"}, {"OBJ_WEIGHT_DIM", "1"}, {"RETURN_LISTS", "NONE"},
                                   {"KEEP_CUTS", "1"}, {"RCB_OUTPUT_LEVEL", "0"}, {"AVERAGE_CUTS", "1"},
                                   {"IMBALANCE_TOL", "1.02"}})
    check(Zoltan_Set_Param(zz_, key, value), "Zoltan_Set_Param");
  check(Zoltan_Set_Num_Obj_Fn(zz_, &PartitionCallbacks::count, this), "Zoltan_Set_Num_Obj_Fn");
  check(Zoltan_Set_Obj_List_Fn(zz_, &PartitionCallbacks::list, this), "Zoltan_Set_Obj_List_Fn");
  check(Zoltan_Set_Num_Geom_Fn(zz_, &PartitionCallbacks::dimensions, this), "Zoltan_Set_Num_Geom_Fn");
  check(Zoltan_Set_Geom_Multi_Fn(zz_, &PartitionCallbacks::points, this), "Zoltan_Set_Geom_Multi_Fn");
  scratch_.resize(static_cast<std::size_t>(ranks_));
}

Partition::~Partition() { Zoltan_Destroy(&zz_); }

void Partition::cut(std::span<const double> x, std::span<const double> y, std::span<const std::uint32_t> ids,
                    std::span<const float> weight, std::span<const float> part_sizes) {
  std::vector<int> parts(static_cast<std::size_t>(ranks_)), index(static_cast<std::size_t>(ranks_), 0);
  std::vector<float> sizes(static_cast<std::size_t>(ranks_), 1.0f);
  for (int k = 0; k < ranks_; ++k) parts[static_cast<std::size_t>(k)] = k;
  if (part_sizes.size() == sizes.size()) sizes.assign(part_sizes.begin(), part_sizes.end());
  check(Zoltan_LB_Set_Part_Sizes(zz_, 1, ranks_, parts.data(), index.data(), sizes.data()), "Zoltan_LB_Set_Part_Sizes");
  x_ = x;
  y_ = y;
  ids_ = ids;
  weight_ = weight;
  int changes = 0, gid_entries = 0, lid_entries = 0, imports = 0, exports = 0;
  ZOLTAN_ID_PTR import_gids = nullptr, import_lids = nullptr, export_gids = nullptr, export_lids = nullptr;
  int *import_procs = nullptr, *import_parts = nullptr, *export_procs = nullptr, *export_parts = nullptr;
  const int rc = Zoltan_LB_Partition(zz_, &changes, &gid_entries, &lid_entries, &imports, &import_gids, &import_lids,
                                     &import_procs, &import_parts, &exports, &export_gids, &export_lids,
                                     &export_procs, &export_parts);
  Zoltan_LB_Free_Part(&import_gids, &import_lids, &import_procs, &import_parts);
  Zoltan_LB_Free_Part(&export_gids, &export_lids, &export_procs, &export_parts);
  x_ = {};
  y_ = {};
  ids_ = {};
  weight_ = {};
  check(rc, "Zoltan_LB_Partition");
  ++cuts_;
  // This process's region (its edges may lie at +-DBL_MAX: the outer regions
  // reach to infinity).
  int dims = 0;
  double z0 = 0.0, z1 = 0.0;
  check(Zoltan_RCB_Box(zz_, rank_, &dims, &box_[0], &box_[1], &z0, &box_[2], &box_[3], &z1), "Zoltan_RCB_Box");
}

int Partition::owner(double x, double y) const {
  double xy[3] = {x, y, 0.0};
  int rank = 0;
  check(Zoltan_LB_Point_Assign(zz_, xy, &rank), "Zoltan_LB_Point_Assign");
  return rank;
}

void Partition::near(double x0, double y0, double x1, double y1, std::vector<int>& out) const {
  int count = 0;
  check(Zoltan_LB_Box_Assign(zz_, x0, y0, 0.0, x1, y1, 0.0, scratch_.data(), &count), "Zoltan_LB_Box_Assign");
  out.insert(out.end(), scratch_.begin(), scratch_.begin() + count);
}

}  // namespace polydem::parallel
