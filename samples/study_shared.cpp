// RunStudyOnRanks: a study's levels over the ranks, put together on rank 0.
#include "samples/study_shared.h"

#include "surfaces/subdivision_surface.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <type_traits>

namespace patchlight {
namespace {

static_assert(std::is_trivially_copyable_v<StudyRow>, "rows travel between ranks as bytes");

struct Cell {
  bool refined = false;  // a refinement level k of the cage; else a tessellation level N
  int level = 0;
  int64_t Cost() const {  // ∝ cells per patch (or base face) edge, squared
    const int64_t n = refined ? int64_t(1) << std::min(level, 30) : level;
    return n * n;
  }
};

// A cell's outcome: [int32 cell][int32 ok][int64 error length][error][int64 rows][rows].
struct CellResult {
  bool ok = false;
  std::string error;
  std::vector<StudyRow> rows;
};

template <typename T>
void Put(std::string* bytes, const T* values, size_t n) {
  bytes->append(reinterpret_cast<const char*>(values), n * sizeof(T));
}

template <typename T>
bool Get(const std::string& bytes, size_t* at, T* values, size_t n) {
  if (bytes.size() - *at < n * sizeof(T)) return false;
  std::memcpy(static_cast<void*>(values), bytes.data() + *at, n * sizeof(T));
  *at += n * sizeof(T);
  return true;
}

void PackCell(int32_t index, const CellResult& r, std::string* bytes) {
  const int32_t ok = r.ok ? 1 : 0;
  const int64_t errorSize = int64_t(r.error.size()), rows = int64_t(r.rows.size());
  Put(bytes, &index, 1);
  Put(bytes, &ok, 1);
  Put(bytes, &errorSize, 1);
  Put(bytes, r.error.data(), r.error.size());
  Put(bytes, &rows, 1);
  Put(bytes, r.rows.data(), r.rows.size());
}

// Unpacks one rank's cells into results[cell]; false on a malformed message (a bug).
bool UnpackCells(const std::string& bytes, std::vector<CellResult>* results) {
  size_t at = 0;
  while (at < bytes.size()) {
    int32_t index = 0, ok = 0;
    int64_t errorSize = 0, rows = 0;
    if (!Get(bytes, &at, &index, 1) || !Get(bytes, &at, &ok, 1) ||
        !Get(bytes, &at, &errorSize, 1) || index < 0 || size_t(index) >= results->size() ||
        errorSize < 0 || bytes.size() - at < size_t(errorSize))
      return false;
    CellResult& r = (*results)[size_t(index)];
    r.ok = ok != 0;
    r.error.assign(bytes.data() + at, size_t(errorSize));
    at += size_t(errorSize);
    if (!Get(bytes, &at, &rows, 1) || rows < 0 ||
        (bytes.size() - at) / sizeof(StudyRow) < size_t(rows))
      return false;
    r.rows.resize(size_t(rows));
    if (!Get(bytes, &at, r.rows.data(), r.rows.size())) return false;
  }
  return true;
}

CellResult ComputeCell(const Cell& cell, const PatchSet& surface, const SubdivisionSurface* cage,
                       const StudyOptions& options) {
  CellResult r;
  if (!cell.refined) {
    r.ok = StudyLevel(surface, options, cell.level, &r.rows, &r.error);
  } else {
    RefinedCage refined;
    r.ok = RefineCage(*cage, cell.level, &refined, &r.error);
    if (r.ok) r.rows = StudyRefinedCage(refined, options.methods);
  }
  return r;
}

}  // namespace

StudyStep RunStudyOnRanks(MpiSession& session, const PatchSet& surface, const StudyOptions& options,
                          bool limitStudy, std::span<const int> refine, StudyResult* result,
                          std::string* error) {
  // RunNormalStudy's refusal of no levels, before any cell (every rank sees it the same).
  if (limitStudy && options.levels.empty())
    return RunNormalStudy(surface, options, result, error) ? StudyStep::Done : StudyStep::Limit;
  const auto* cage = dynamic_cast<const SubdivisionSurface*>(&surface);
  std::vector<Cell> cells;
  if (limitStudy)
    for (int level : options.levels) cells.push_back({false, level});
  if (cage)
    for (int k : refine) cells.push_back({true, k});

  // Handed out most expensive first, so that the last cells to go are the small ones.
  std::vector<int> order(cells.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return cells[a].Cost() > cells[b].Cost(); });
  std::string mine;
  {
    SharedWork work(session, WorkAssignment::Dynamic);
    for (int i; (i = work.Next(int(cells.size()))) >= 0;)
      PackCell(order[i], ComputeCell(cells[order[i]], surface, cage, options), &mine);
    work.Finish();
  }
  const std::vector<std::string> parts = session.GatherToRoot(mine);
  if (session.Rank() != 0) return StudyStep::Done;

  std::vector<CellResult> results(cells.size());
  for (const std::string& part : parts)
    if (!UnpackCells(part, &results)) {
      *error = "internal error: a rank's study message is malformed";
      return StudyStep::Limit;
    }
  // The serial order: the limit levels, the cage check, the refinement levels.
  StudyResult out;
  for (size_t c = 0; c < cells.size(); ++c) {
    if (!results[c].ok) {
      *error = results[c].error;
      return cells[c].refined ? StudyStep::Refine : StudyStep::Limit;
    }
    out.rows.insert(out.rows.end(), results[c].rows.begin(), results[c].rows.end());
  }
  if (!refine.empty() && !cage) return StudyStep::NotACage;
  out.orders = ConvergenceOrders(out.rows);
  *result = std::move(out);
  return StudyStep::Done;
}

}  // namespace patchlight
