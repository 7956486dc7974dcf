#ifndef ferroslosh_core_checkpoint_h
#define ferroslosh_core_checkpoint_h

#include <deal.II/base/mpi.h>

#include <cstdint>
#include <string>
#include <vector>

namespace ferroslosh
{
  using namespace dealii;

  /**
   * A sequential binary archive: values are put in one order and got back
   * in the same order. Every value is tagged with its kind, so a checkpoint
   * read by a different code version fails with a message instead of
   * reading garbage.
   */
  class Archive
  {
  public:
    Archive() = default;
    /** An archive to read from `data`. */
    explicit Archive(std::string data);

    Archive &
    put(const double value);
    Archive &
    put(const std::uint64_t value);
    Archive &
    put(const std::string &value);
    Archive &
    put(const std::vector<double> &values);

    double
    get_double();
    std::uint64_t
    get_integer();
    std::string
    get_string();
    std::vector<double>
    get_vector();

    const std::string &
    data() const;

    /** True when every value has been got (an older checkpoint may end
     * before values a newer version appends). */
    bool
    at_end() const;

  private:
    void
    expect(const char tag);
    void
    read(void *destination, const std::size_t bytes);

    std::string buffer;
    std::size_t position = 0;
  };

  /**
   * The checkpoint of a time-dependent run in `directory/checkpoint/`: the
   * state every rank shares (written by rank 0, `state.bin`) and each rank's
   * own part of the distributed vectors (`rank-NNNN.bin`). A new checkpoint
   * is written into `checkpoint.new/` and replaces the old one by a rename
   * once every rank has written its part, so that a run killed at any
   * moment leaves one complete checkpoint behind.
   */
  namespace Checkpoint
  {
    void
    write(const MPI_Comm     mpi_communicator,
          const std::string &directory,
          const Archive     &shared,
          const Archive     &local);

    /**
     * Read the checkpoint in `directory`, if there is one; false if not.
     * A checkpoint written by another number of ranks is refused (an
     * exception naming both counts).
     */
    bool
    read(const MPI_Comm     mpi_communicator,
         const std::string &directory,
         Archive           &shared,
         Archive           &local);

    /**
     * Read only the shared state of the checkpoint in `directory`, whatever
     * number of ranks wrote it (for states that do not depend on the
     * partition, such as a particle run's); false if there is none.
     */
    bool
    read_shared(const std::string &directory, Archive &shared);

    /** Remove the checkpoint of a finished run (rank 0). */
    void
    remove(const MPI_Comm mpi_communicator, const std::string &directory);
  } // namespace Checkpoint
} // namespace ferroslosh

#endif
