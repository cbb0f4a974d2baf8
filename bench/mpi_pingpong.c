/* The round trip of one dynamic tile request (bench/scaling_sim.py's --request-latency): rank 1
 * sends rank 0 one int and waits for one int back, as a worker asks patchlight's dispatcher for
 * its next tile; rank 0 answers the way the dispatcher does (MPI_Iprobe, and a 50 µs sleep when
 * nothing is pending, so that it does not spin a core away from rank 0's own tiles), or with a
 * blocking receive when run with the argument "block". Prints the median and the mean round trip
 * of 2000 requests after 200 warm-up ones. Not part of the build (it needs only mpicc):
 *   mpicc -O2 -o build/release/mpi_pingpong bench/mpi_pingpong.c
 *   mpirun -np 2 build/release/mpi_pingpong [block]   (with the loopback-only environment of docs/cluster.md)
 */
#include <mpi.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

enum { kWarmUp = 200, kRequests = 2000 };

static int Compare(const void* a, const void* b) {
  const double x = *(const double*)a, y = *(const double*)b;
  return (x > y) - (x < y);
}

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0, size = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const int block = argc > 1 && strcmp(argv[1], "block") == 0;
  if (size != 2) {
    if (rank == 0) fprintf(stderr, "mpi_pingpong: expected 2 ranks\n");
    MPI_Finalize();
    return 1;
  }
  static double trips[kRequests];
  for (int i = 0; i < kWarmUp + kRequests; ++i) {
    int value = i;
    if (rank == 0) {
      if (!block) {
        int pending = 0;
        while (!pending) {
          MPI_Iprobe(1, 0, MPI_COMM_WORLD, &pending, MPI_STATUS_IGNORE);
          if (!pending) {
            const struct timespec pause = {0, 50000};
            nanosleep(&pause, NULL);
          }
        }
      }
      MPI_Recv(&value, 1, MPI_INT, 1, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      MPI_Send(&value, 1, MPI_INT, 1, 1, MPI_COMM_WORLD);
    } else {
      const double t0 = MPI_Wtime();
      MPI_Send(&value, 1, MPI_INT, 0, 0, MPI_COMM_WORLD);
      MPI_Recv(&value, 1, MPI_INT, 0, 1, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      if (i >= kWarmUp) trips[i - kWarmUp] = MPI_Wtime() - t0;
    }
  }
  if (rank == 1) {
    double sum = 0.0;
    for (int i = 0; i < kRequests; ++i) sum += trips[i];
    qsort(trips, kRequests, sizeof trips[0], Compare);
    printf("round trip: median %.1f us, mean %.1f us (%d requests, %s)\n",
           1e6 * trips[kRequests / 2], 1e6 * sum / kRequests, kRequests,
           block ? "blocking receive" : "Iprobe + 50 us sleep");
  }
  MPI_Finalize();
  return 0;
}
