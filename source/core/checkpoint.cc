#include <ferroslosh/core/checkpoint.h>
#include <ferroslosh/core/parameters.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/utilities.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace ferroslosh
{
  namespace
  {
    constexpr char tag_double = 'd', tag_integer = 'i', tag_string = 's',
                   tag_vector = 'v';

    /** Written first into every file: a checkpoint of another format is
     * refused. */
    const std::string magic = "ferroslosh-checkpoint-1";

    std::string
    rank_file(const std::string &folder, const unsigned int rank)
    {
      return folder + "/rank-" + Utilities::int_to_string(rank, 4) + ".bin";
    }

    void
    write_file(const std::string &path, const std::string &contents)
    {
      std::ofstream out(path, std::ios::binary);
      out << magic << '\n' << contents;
      out.flush();
      AssertThrow(out.good(),
                  ExcMessage("Writing the checkpoint file <" + path +
                             "> failed."));
    }

    std::string
    read_file(const std::string &path)
    {
      std::ifstream in(path, std::ios::binary);
      AssertThrow(in.good(),
                  ExcMessage("The checkpoint file <" + path +
                             "> cannot be read."));
      std::string header;
      std::getline(in, header);
      AssertThrow(header == magic,
                  ExcMessage("<" + path +
                             "> is not a checkpoint of this version of "
                             "ferroslosh; remove the checkpoint folder to "
                             "start the run afresh."));
      std::ostringstream contents;
      contents << in.rdbuf();
      return contents.str();
    }
  } // namespace



  Archive::Archive(std::string data)
    : buffer(std::move(data))
  {
  }



  Archive &
  Archive::put(const double value)
  {
    buffer += tag_double;
    buffer.append(reinterpret_cast<const char *>(&value), sizeof(value));
    return *this;
  }



  Archive &
  Archive::put(const std::uint64_t value)
  {
    buffer += tag_integer;
    buffer.append(reinterpret_cast<const char *>(&value), sizeof(value));
    return *this;
  }



  Archive &
  Archive::put(const std::string &value)
  {
    buffer += tag_string;
    const std::uint64_t size = value.size();
    buffer.append(reinterpret_cast<const char *>(&size), sizeof(size));
    buffer += value;
    return *this;
  }



  Archive &
  Archive::put(const std::vector<double> &values)
  {
    buffer += tag_vector;
    const std::uint64_t size = values.size();
    buffer.append(reinterpret_cast<const char *>(&size), sizeof(size));
    buffer.append(reinterpret_cast<const char *>(values.data()),
                  size * sizeof(double));
    return *this;
  }



  void
  Archive::read(void *destination, const std::size_t bytes)
  {
    AssertThrow(position + bytes <= buffer.size(),
                ExcMessage("The checkpoint ends early (truncated or written "
                           "by another version)."));
    std::memcpy(destination, buffer.data() + position, bytes);
    position += bytes;
  }



  void
  Archive::expect(const char tag)
  {
    char found = 0;
    read(&found, 1);
    AssertThrow(found == tag,
                ExcMessage("The checkpoint's contents do not match what this "
                           "version of ferroslosh writes; remove the "
                           "checkpoint folder to start afresh."));
  }



  double
  Archive::get_double()
  {
    expect(tag_double);
    double value;
    read(&value, sizeof(value));
    return value;
  }



  std::uint64_t
  Archive::get_integer()
  {
    expect(tag_integer);
    std::uint64_t value;
    read(&value, sizeof(value));
    return value;
  }



  std::string
  Archive::get_string()
  {
    expect(tag_string);
    std::uint64_t size;
    read(&size, sizeof(size));
    std::string value(size, '\0');
    read(value.data(), size);
    return value;
  }



  std::vector<double>
  Archive::get_vector()
  {
    expect(tag_vector);
    std::uint64_t size;
    read(&size, sizeof(size));
    std::vector<double> values(size);
    read(values.data(), size * sizeof(double));
    return values;
  }



  bool
  Archive::at_end() const
  {
    return position >= buffer.size();
  }



  const std::string &
  Archive::data() const
  {
    return buffer;
  }



  namespace Checkpoint
  {
    void
    write(const MPI_Comm     mpi_communicator,
          const std::string &directory,
          const Archive     &shared,
          const Archive     &local)
    {
      const unsigned int rank =
        Utilities::MPI::this_mpi_process(mpi_communicator);
      const unsigned int n_ranks =
        Utilities::MPI::n_mpi_processes(mpi_communicator);
      const std::string fresh   = directory + "/checkpoint.new";
      const std::string current = directory + "/checkpoint";
      if (rank == 0)
        {
          std::filesystem::remove_all(fresh);
          std::filesystem::create_directories(fresh);
          Archive header;
          header.put(std::uint64_t(n_ranks));
          write_file(fresh + "/state.bin", header.data() + shared.data());
        }
      MPI_Barrier(mpi_communicator);
      write_file(rank_file(fresh, rank), local.data());
      MPI_Barrier(mpi_communicator);
      if (rank == 0)
        {
          // The old checkpoint goes only once the new one is complete;
          // between the two renames a reader finds checkpoint.old.
          const std::string old = directory + "/checkpoint.old";
          std::filesystem::remove_all(old);
          if (std::filesystem::exists(current))
            std::filesystem::rename(current, old);
          std::filesystem::rename(fresh, current);
          std::filesystem::remove_all(old);
        }
      MPI_Barrier(mpi_communicator);
    }



    namespace
    {
      // The folder of the last complete checkpoint in `directory`, or ""
      // if there is none: a run killed between the two renames of write()
      // left it in checkpoint.old.
      std::string
      complete_checkpoint(const std::string &directory)
      {
        for (const std::string name : {"/checkpoint", "/checkpoint.old"})
          if (std::filesystem::exists(directory + name + "/state.bin"))
            return directory + name;
        return "";
      }
    } // namespace



    bool
    read(const MPI_Comm     mpi_communicator,
         const std::string &directory,
         Archive           &shared,
         Archive           &local)
    {
      const unsigned int rank =
        Utilities::MPI::this_mpi_process(mpi_communicator);
      const unsigned int n_ranks =
        Utilities::MPI::n_mpi_processes(mpi_communicator);
      const std::string folder = complete_checkpoint(directory);
      if (folder.empty())
        return false;
      shared                      = Archive(read_file(folder + "/state.bin"));
      const std::uint64_t written = shared.get_integer();
      if (written != n_ranks)
        throw InputError("The checkpoint in <" + folder + "> was written by " +
                         std::to_string(written) +
                         " MPI rank(s); resume it on as many (this run has " +
                         std::to_string(n_ranks) +
                         "), or remove the folder (or set <Checkpoint/"
                         "Resume> = false) to start afresh.");
      local = Archive(read_file(rank_file(folder, rank)));
      return true;
    }



    bool
    read_shared(const std::string &directory, Archive &shared)
    {
      const std::string folder = complete_checkpoint(directory);
      if (folder.empty())
        return false;
      shared = Archive(read_file(folder + "/state.bin"));
      shared.get_integer(); // the rank count of the writer
      return true;
    }



    void
    remove(const MPI_Comm mpi_communicator, const std::string &directory)
    {
      MPI_Barrier(mpi_communicator);
      if (Utilities::MPI::this_mpi_process(mpi_communicator) == 0)
        {
          std::filesystem::remove_all(directory + "/checkpoint");
          std::filesystem::remove_all(directory + "/checkpoint.old");
          std::filesystem::remove_all(directory + "/checkpoint.new");
        }
      MPI_Barrier(mpi_communicator);
    }
  } // namespace Checkpoint
} // namespace ferroslosh
