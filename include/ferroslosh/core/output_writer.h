#ifndef ferroslosh_core_output_writer_h
#define ferroslosh_core_output_writer_h

#include <ferroslosh/core/parameters.h>

#include <deal.II/base/mpi.h>

#include <deal.II/numerics/data_out.h>

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace ferroslosh
{
  using namespace dealii;

  /**
   * An ordered JSON object for summary.json: values are formatted when set
   * (doubles with 12 significant digits, non-finite numbers as null).
   */
  class JsonObject
  {
  public:
    JsonObject &
    set(const std::string &key, const double value);
    JsonObject &
    set(const std::string &key, const long long value);
    JsonObject &
    set(const std::string &key, const unsigned long long value);
    JsonObject &
    set(const std::string &key, const unsigned int value);
    JsonObject &
    set(const std::string &key, const int value);
    JsonObject &
    set(const std::string &key, const bool value);
    JsonObject &
    set(const std::string &key, const std::string &value);
    JsonObject &
    set(const std::string &key, const char *value);
    JsonObject &
    set(const std::string &key, const std::vector<double> &values);
    JsonObject &
    set(const std::string &key, const std::vector<std::string> &values);
    JsonObject &
    set(const std::string &key, const JsonObject &value);

    /** Append the entries of `other` to this object. */
    JsonObject &
    append(const JsonObject &other);

    std::string
    str(const unsigned int indent = 0) const;

  private:
    /** Set `key` to the JSON text `value`, in place if it is already set. */
    void
    put(const std::string &key, const std::string &value);

    std::vector<std::pair<std::string, std::string>> entries;
  };

  /**
   * Writes the files of a run into its output directory: graphics series
   * and text files (CSV, JSON) written by rank 0 into a temporary file and
   * renamed, so that no reader ever sees a half written file.
   *
   * A graphics series `name` is, in the `vtu` format, one name-NNNN.vtu per
   * step in serial (.pvtu + one .vtu per rank in parallel) listed in
   * name.pvd; in the `hdf5` format one name-NNNN.h5 per step with mesh and
   * data, written collectively by all ranks, listed in name.xdmf.
   */
  class OutputWriter
  {
  public:
    /** `format`: Output/Output format. */
    OutputWriter(
      const MPI_Comm                 mpi_communicator,
      const std::string             &directory,
      const OutputParameters::Format format = OutputParameters::Format::vtu);

    /** Create the directory (rank 0) and wait for it on all ranks. */
    void
    create_directory() const;

    template <int dim>
    void
    write_solution(const DataOut<dim> &data_out,
                   const unsigned int  step,
                   const double        time,
                   const std::string  &name = "solution");

    /** Write `contents` to `directory/name` atomically (rank 0 only). */
    void
    write_text_file(const std::string &name, const std::string &contents) const;

    /** Write the ParaView collection `directory/name` of the (time, file)
     * `records`, times to 12 digits (rank 0 only). */
    void
    write_pvd(const std::string                                 &name,
              const std::vector<std::pair<double, std::string>> &records) const;

    const std::string &
    directory() const;

    /**
     * The records of every graphics series written so far, as text (for a
     * checkpoint), and their restoration: the series' .pvd or .xdmf
     * written after a restart then lists the steps before it too.
     */
    std::string
    series_records() const;
    void
    restore_series_records(const std::string &text);

  private:
    const MPI_Comm                 mpi_communicator;
    const std::string              output_directory;
    const OutputParameters::Format format;
    /**
     * Each series' records by name: (time, file name) for .pvd, (time,
     * XDMF grid element) for .xdmf.
     */
    std::map<std::string, std::vector<std::pair<double, std::string>>> records;
  };
} // namespace ferroslosh

#endif
