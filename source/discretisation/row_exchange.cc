#include <deal.II/base/exceptions.h>
#include <deal.II/base/index_set.h>

#include <alesph/discretisation/row_exchange.h>

#include <algorithm>

namespace alesph
{
  using namespace dealii;

  namespace
  {
    // our own tag, apart from deal.II's partitioner channels; an exchange
    // completes before the next starts, so one tag serves every level
    constexpr int row_exchange_tag = 7301;
  } // namespace

  void
  RowExchange::reinit(const Utilities::MPI::Partitioner &nodes,
                      const std::vector<unsigned int>   &ghosts)
  {
    comm    = nodes.get_mpi_communicator();
    n_owned = nodes.locally_owned_size();
    const IndexSet                      &all_ghosts = nodes.ghost_indices();
    IndexSet                             subset(nodes.size());
    std::vector<types::global_dof_index> global;
    global.reserve(ghosts.size());
    for (const unsigned int b : ghosts)
      {
        Assert(b >= n_owned && b < n_owned + nodes.n_ghost_indices(),
               ExcIndexRange(b, n_owned, n_owned + nodes.n_ghost_indices()));
        global.push_back(all_ghosts.nth_index_in_set(b - n_owned));
      }
    std::sort(global.begin(), global.end());
    global.erase(std::unique(global.begin(), global.end()), global.end());
    subset.add_indices(global.begin(), global.end());
    subset.compress();

    Utilities::MPI::Partitioner p(nodes.locally_owned_range(), comm);
    p.set_ghost_indices(subset, all_ghosts);

    send_to   = p.import_targets();
    recv_from = p.ghost_targets();
    send_rows.clear();
    for (const auto &r : p.import_indices())
      for (unsigned int i = r.first; i < r.second; ++i)
        send_rows.push_back(i);
    recv_rows.clear();
    for (const auto &r : p.ghost_indices_within_larger_ghost_set())
      for (unsigned int i = r.first; i < r.second; ++i)
        recv_rows.push_back(i);
    n_send = send_rows.size();
    n_recv = recv_rows.size();
    Assert(n_recv == p.n_ghost_indices(), ExcInternalError());
    requests.resize(send_to.size() + recv_from.size());
  }

  void
  RowExchange::exchange(double *data, const unsigned int width)
  {
    if (send_to.empty() && recv_from.empty())
      return;
    send_buffer.resize(std::size_t(width) * n_send);
    recv_buffer.resize(std::size_t(width) * n_recv);
    unsigned int q = 0;
    // one message per rank, its rows consecutive in the buffer
    const auto post = [&](const bool send) {
      std::size_t offset = 0;
      for (const auto &[rank, rows] : send ? send_to : recv_from)
        {
          double   *buffer = (send ? send_buffer : recv_buffer).data() + offset;
          const int count  = int(width * rows);
          const int ierr   = send ? MPI_Isend(buffer,
                                            count,
                                            MPI_DOUBLE,
                                            int(rank),
                                            row_exchange_tag,
                                            comm,
                                            &requests[q++]) :
                                    MPI_Irecv(buffer,
                                            count,
                                            MPI_DOUBLE,
                                            int(rank),
                                            row_exchange_tag,
                                            comm,
                                            &requests[q++]);
          AssertThrowMPI(ierr);
          offset += std::size_t(width) * rows;
        }
    };
    post(false);
    for (unsigned int k = 0; k < n_send; ++k)
      std::copy_n(data + std::size_t(width) * send_rows[k],
                  width,
                  send_buffer.data() + std::size_t(width) * k);
    post(true);
    const int ierr = MPI_Waitall(int(q), requests.data(), MPI_STATUSES_IGNORE);
    AssertThrowMPI(ierr);
    double *ghost = data + std::size_t(width) * n_owned;
    for (unsigned int k = 0; k < n_recv; ++k)
      std::copy_n(recv_buffer.data() + std::size_t(width) * k,
                  width,
                  ghost + std::size_t(width) * recv_rows[k]);
  }
} // namespace alesph
