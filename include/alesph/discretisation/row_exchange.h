#pragma once

#include <deal.II/base/mpi.h>
#include <deal.II/base/partitioner.h>

#include <memory>
#include <utility>
#include <vector>

namespace alesph
{
  /**
   * A ghost exchange of a subset of the ghost nodes (ours; the multirate
   * levels of doc/multirate.md, "The ghost exchange of a level"): the rows
   * of the ghost nodes a level's pair loops read, sent by their owners,
   * where the node vectors' update_ghost_values() sends every ghost row.
   * Built on a node partitioner whose ghosts are the subset of the graph's
   * scalar partitioner's (deal.II's Utilities::MPI::Partitioner with a
   * larger ghost set, as the class's documentation describes for local
   * time stepping); the exchange itself moves whole rows of C doubles of a
   * node-major array (owned rows, then the ghost rows in the scalar
   * partitioner's order), so one set-up serves fields of any width.
   *
   * The values a received row gets are those update_ghost_values() would
   * give it; the other ghost rows are left as they are.
   */
  class RowExchange
  {
  public:
    /**
     * Set up from the graph's scalar partitioner @p nodes and the local
     * indices @p ghosts (each >= nodes.locally_owned_size(), any order,
     * repeats allowed) of the ghost rows this rank needs. Collective over
     * the partitioner's communicator.
     */
    void
    reinit(const dealii::Utilities::MPI::Partitioner &nodes,
           const std::vector<unsigned int>           &ghosts);

    /**
     * Send the owned rows the other ranks need and receive this rank's
     * subset of ghost rows, into @p data (@p width doubles per node,
     * node-major over owned and ghost nodes). Collective.
     */
    void
    exchange(double *data, const unsigned int width);

    /** Ghost rows received by one exchange on this rank. */
    unsigned int
    n_received() const
    {
      return n_recv;
    }

  private:
    MPI_Comm     comm    = MPI_COMM_SELF;
    unsigned int n_owned = 0, n_recv = 0, n_send = 0;
    /** (rank, rows) to send and receive, in the partitioner's order. */
    std::vector<std::pair<unsigned int, unsigned int>> send_to, recv_from;
    /** The owned rows to send, in order (import indices, expanded). */
    std::vector<unsigned int> send_rows;
    /** The ghost positions (0-based within the ghosts) of the received
     * rows, in order. */
    std::vector<unsigned int> recv_rows;
    std::vector<double>       send_buffer, recv_buffer;
    std::vector<MPI_Request>  requests;
  };
} // namespace alesph
