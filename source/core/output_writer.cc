#include <ferroslosh/core/output_writer.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace ferroslosh
{
  namespace
  {
    std::string
    quoted(const std::string &text)
    {
      std::string result = "\"";
      for (const char c : text)
        {
          if (c == '"' || c == '\\')
            result += '\\';
          if (c == '\n')
            {
              result += "\\n";
              continue;
            }
          result += c;
        }
      return result + "\"";
    }



    std::string
    number(const double value)
    {
      if (!std::isfinite(value))
        return "null";
      std::ostringstream s;
      s << std::setprecision(12) << value;
      return s.str();
    }
  } // namespace



  JsonObject &
  JsonObject::set(const std::string &key, const double value)
  {
    put(key, number(value));
    return *this;
  }



  JsonObject &
  JsonObject::set(const std::string &key, const long long value)
  {
    put(key, std::to_string(value));
    return *this;
  }



  JsonObject &
  JsonObject::set(const std::string &key, const unsigned long long value)
  {
    put(key, std::to_string(value));
    return *this;
  }



  JsonObject &
  JsonObject::set(const std::string &key, const unsigned int value)
  {
    put(key, std::to_string(value));
    return *this;
  }



  JsonObject &
  JsonObject::set(const std::string &key, const int value)
  {
    put(key, std::to_string(value));
    return *this;
  }



  JsonObject &
  JsonObject::set(const std::string &key, const bool value)
  {
    put(key, value ? "true" : "false");
    return *this;
  }



  JsonObject &
  JsonObject::set(const std::string &key, const std::string &value)
  {
    put(key, quoted(value));
    return *this;
  }



  JsonObject &
  JsonObject::set(const std::string &key, const char *value)
  {
    return set(key, std::string(value));
  }



  JsonObject &
  JsonObject::set(const std::string &key, const std::vector<double> &values)
  {
    std::string list = "[";
    for (unsigned int i = 0; i < values.size(); ++i)
      list += (i > 0 ? ", " : "") + number(values[i]);
    put(key, list + "]");
    return *this;
  }



  JsonObject &
  JsonObject::set(const std::string              &key,
                  const std::vector<std::string> &values)
  {
    std::string list = "[";
    for (unsigned int i = 0; i < values.size(); ++i)
      list += (i > 0 ? ", " : "") + quoted(values[i]);
    put(key, list + "]");
    return *this;
  }



  JsonObject &
  JsonObject::set(const std::string &key, const JsonObject &value)
  {
    put(key, "\x01" + value.str(0)); // mark: nested
    return *this;
  }



  void
  JsonObject::put(const std::string &key, const std::string &value)
  {
    for (auto &entry : entries)
      if (entry.first == key)
        {
          entry.second = value;
          return;
        }
    entries.emplace_back(key, value);
  }



  JsonObject &
  JsonObject::append(const JsonObject &other)
  {
    for (const auto &[key, value] : other.entries)
      put(key, value);
    return *this;
  }



  std::string
  JsonObject::str(const unsigned int indent) const
  {
    const std::string pad(indent + 2, ' ');
    std::string       result = "{\n";
    for (unsigned int i = 0; i < entries.size(); ++i)
      {
        std::string value = entries[i].second;
        if (!value.empty() && value[0] == '\x01')
          {
            // Re-indent a nested object.
            value.erase(0, 1);
            std::string shifted;
            for (const char c : value)
              {
                shifted += c;
                if (c == '\n')
                  shifted += pad;
              }
            value = shifted;
          }
        result += pad + quoted(entries[i].first) + ": " + value +
                  (i + 1 < entries.size() ? ",\n" : "\n");
      }
    return result + std::string(indent, ' ') + "}";
  }



  OutputWriter::OutputWriter(const MPI_Comm                 mpi_communicator,
                             const std::string             &directory,
                             const OutputParameters::Format format)
    : mpi_communicator(mpi_communicator)
    , output_directory(directory)
    , format(format)
  {
  }



  void
  OutputWriter::create_directory() const
  {
    if (Utilities::MPI::this_mpi_process(mpi_communicator) == 0)
      std::filesystem::create_directories(output_directory);
    MPI_Barrier(mpi_communicator);
  }



  const std::string &
  OutputWriter::directory() const
  {
    return output_directory;
  }



  void
  OutputWriter::write_text_file(const std::string &name,
                                const std::string &contents) const
  {
    if (Utilities::MPI::this_mpi_process(mpi_communicator) != 0)
      return;
    const std::string path      = output_directory + "/" + name;
    const std::string temporary = path + ".partial";
    {
      std::ofstream out(temporary);
      out << contents;
      AssertThrow(out.good(),
                  ExcMessage("Writing <" + temporary + "> failed."));
    }
    std::filesystem::rename(temporary, path);
  }



  template <int dim>
  void
  OutputWriter::write_solution(const DataOut<dim> &data_out,
                               const unsigned int  step,
                               const double        time,
                               const std::string  &name)
  {
    const unsigned int n_ranks =
      Utilities::MPI::n_mpi_processes(mpi_communicator);
    const unsigned int rank =
      Utilities::MPI::this_mpi_process(mpi_communicator);
    const std::string base = name + "-" + Utilities::int_to_string(step, 4);

    auto &series = records[name];
    if (format == OutputParameters::Format::hdf5)
      {
        // Mesh and data of this step in one file, written by all ranks
        // together; cell data stays piecewise constant (no merging of the
        // cells' shared vertices).
        DataOutBase::DataOutFilter filter(
          DataOutBase::DataOutFilterFlags(false, true));
        data_out.write_filtered_data(filter);
        const std::string file = base + ".h5";
        data_out.write_hdf5_parallel(filter,
                                     output_directory + "/" + file,
                                     mpi_communicator);
        const XDMFEntry entry =
          data_out.create_xdmf_entry(filter, file, time, mpi_communicator);
        series.emplace_back(
          time,
          entry.get_xdmf_content(3, ReferenceCells::get_hypercube<dim>()));
        if (rank == 0)
          {
            std::ostringstream xdmf;
            xdmf << "<?xml version=\"1.0\" ?>\n"
                 << "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
                 << "<Xdmf Version=\"2.0\">\n"
                 << "  <Domain>\n"
                 << "    <Grid Name=\"CellTime\" GridType=\"Collection\" "
                 << "CollectionType=\"Temporal\">\n";
            for (const auto &record : series)
              xdmf << record.second;
            xdmf << "    </Grid>\n  </Domain>\n</Xdmf>\n";
            write_text_file(name + ".xdmf", xdmf.str());
          }
        return;
      }

    std::string record;
    if (n_ranks == 1)
      {
        record = base + ".vtu";
        std::ofstream out(output_directory + "/" + record);
        data_out.write_vtu(out);
      }
    else
      {
        const std::string piece =
          base + "." + Utilities::int_to_string(rank, 4) + ".vtu";
        std::ofstream out(output_directory + "/" + piece);
        data_out.write_vtu(out);
        record = base + ".pvtu";
        if (rank == 0)
          {
            std::vector<std::string> pieces;
            for (unsigned int r = 0; r < n_ranks; ++r)
              pieces.push_back(base + "." + Utilities::int_to_string(r, 4) +
                               ".vtu");
            std::ofstream master(output_directory + "/" + record);
            data_out.write_pvtu_record(master, pieces);
          }
      }

    series.emplace_back(time, record);
    write_pvd(name + ".pvd", series);
  }



  void
  OutputWriter::write_pvd(
    const std::string                                 &name,
    const std::vector<std::pair<double, std::string>> &records) const
  {
    std::ostringstream pvd;
    pvd << std::setprecision(12);
    DataOutBase::write_pvd_record(pvd, records);
    write_text_file(name, pvd.str());
  }



  std::string
  OutputWriter::series_records() const
  {
    // Per record: the series name, the time and the record's length and
    // text (an XDMF element spans lines).
    std::ostringstream out;
    out << std::setprecision(17);
    for (const auto &[name, series] : records)
      for (const auto &[time, text] : series)
        out << name << ' ' << time << ' ' << text.size() << ' ' << text;
    return out.str();
  }



  void
  OutputWriter::restore_series_records(const std::string &text)
  {
    records.clear();
    std::istringstream in(text);
    std::string        name;
    double             time;
    std::size_t        length;
    while (in >> name >> time >> length)
      {
        in.get(); // the blank before the text
        std::string record(length, ' ');
        in.read(record.data(), length);
        records[name].emplace_back(time, record);
      }
  }



  template void
  OutputWriter::write_solution(const DataOut<2> &,
                               unsigned int,
                               double,
                               const std::string &);
  template void
  OutputWriter::write_solution(const DataOut<3> &,
                               unsigned int,
                               double,
                               const std::string &);
} // namespace ferroslosh
