// patchlight — the command line: `patchlight study` over the ranks of an MPI job.
//
// The study's cells are its levels: each level N of the limit-tessellation study and each
// refinement level k of the refined-cage study is computed whole by one rank (handed out by
// rank 0, most expensive first), and rank 0 puts the rows together in the serial order and
// computes the convergence orders over them. Cells are independent (each builds its own mesh
// from the surface, the options and the seed), so rank 0's StudyResult equals the serial one
// bit for bit and the CSV and JSON are the same bytes.
#pragma once

#include "samples/mpi_session.h"
#include "surfaces/normal_study.h"

#include <span>
#include <string>

namespace patchlight {

/// Which step of the study failed, in the serial order: the limit study, the check that the
/// model is a subdivision cage (for --refine), the refined-cage study.
enum class StudyStep { Done, Limit, NotACage, Refine };

/// The study of `surface` (the limit study when `limitStudy`, the refined cages of `refine`
/// when not empty) on every rank of `session` (a collective). Rank 0 gets the result and, on
/// failure, the failing step with the error RunNormalStudy or RefineCage gives; the other ranks
/// get Done and no rows.
StudyStep RunStudyOnRanks(MpiSession& session, const PatchSet& surface, const StudyOptions& options,
                          bool limitStudy, std::span<const int> refine, StudyResult* result,
                          std::string* error);

}  // namespace patchlight
