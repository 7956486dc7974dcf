#include <ferroslosh/coupling/study_parameters.h>

#include <deal.II/base/utilities.h>

#include <sstream>

namespace ferroslosh
{
  const std::vector<std::string> &
  option_names(StudyParameters::Winding)
  {
    static const std::vector<std::string> names = {"horizontal",
                                                   "vertical",
                                                   "both"};
    return names;
  }



  bool
  StudyParameters::enabled() const
  {
    return !entry.empty();
  }



  std::vector<double>
  StudyParameters::numeric_values() const
  {
    std::vector<double> numbers;
    for (const auto &value : values)
      numbers.push_back(Utilities::string_to_double(value));
    return numbers;
  }



  void
  StudyParameters::declare_parameters(ParameterHandler &prm)
  {
    const StudyParameters defaults;
    prm.enter_subsection("Study");
    prm.declare_entry(
      "Entry",
      defaults.entry,
      Patterns::Anything(),
      "The entry a design study varies (chapter 3), as its path "
      "Section/Entry name, e.g. Magnets/Distance to tank; any numeric entry "
      "of the scene but those of Study and Excitation/Frequency and "
      "Frequencies (the search sets the frequency). Empty: no study. A "
      "study needs <Scene/Physics> with magnetics and flow.");
    prm.declare_entry(
      "Values",
      "",
      Patterns::List(Patterns::Double(), 0, 200, ","),
      "The values the entry takes, strictly increasing, at most 200, in the "
      "entry's own unit; each must lie in the entry's own range (checked "
      "before any point runs).");
    prm.declare_entry("Scan span",
                      number_to_string(defaults.scan_span),
                      Patterns::Double(0.01, 0.9),
                      "Half width s of the coarse scan relative to the first "
                      "linear sloshing mode f_1 of Eq. (3.1) for each "
                      "value's geometry: the scan covers [(1 - s) f_1, "
                      "(1 + s) f_1] (dimensionless), in [0.01, 0.9].");
    prm.declare_entry("Scan points",
                      std::to_string(defaults.scan_points),
                      Patterns::Integer(3, 101),
                      "Number of evenly spaced frequencies of the coarse "
                      "scan, in [3, 101]; while the largest EMF lies at an "
                      "end the scan grows past it, at most 4 points per "
                      "end.");
    prm.declare_entry("Frequency tolerance",
                      number_to_string(defaults.tolerance),
                      Patterns::Double(1e-4, 10),
                      "The refinement halves the bracket around each peak "
                      "until its half width is at most this (Hz), in [1e-4, "
                      "10]; a tolerance at least the scan's spacing runs the "
                      "scan only.");
    prm.declare_entry("Candidate ratio",
                      number_to_string(defaults.candidate_ratio),
                      Patterns::Double(0, 1),
                      "Every local maximum of the scan with an EMF at least "
                      "this fraction of the largest is refined "
                      "(dimensionless), in [0, 1]: a first-mode peak that "
                      "falls between scan points is not lost to the lower "
                      "internal resonance near 1.5 Hz (Sec. 2.3.2.1). 1 "
                      "refines the highest scan point only.");
    prm.declare_entry("Winding",
                      option_name(defaults.winding),
                      option_pattern<Winding>(),
                      "The winding(s) whose EMF RMS the search maximises: "
                      "horizontal (Config. 1 of chapter 3), vertical "
                      "(Config. 2) or both (one search each, sharing their "
                      "points).");
    prm.leave_subsection();
  }



  void
  StudyParameters::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Study");
    entry           = Utilities::trim(prm.get("Entry"));
    values          = Utilities::split_string_list(prm.get("Values"), ',');
    scan_span       = prm.get_double("Scan span");
    scan_points     = prm.get_integer("Scan points");
    tolerance       = prm.get_double("Frequency tolerance");
    candidate_ratio = prm.get_double("Candidate ratio");
    winding         = get_option<Winding>(prm, "Study", "Winding");
    prm.leave_subsection();

    if (!enabled())
      {
        if (!values.empty())
          throw InputError("The entry <Study/Values> lists values, but "
                           "<Study/Entry> names no entry to vary.");
        return;
      }
    const auto parts = Utilities::split_string_list(entry, '/');
    if (parts.size() < 2)
      throw InputError("The entry <Study/Entry> = <" + entry +
                       "> is not a path Section/Entry name (e.g. "
                       "Magnets/Distance to tank).");
    if (parts.front() == "Study" ||
        (parts.size() == 2 && parts.front() == "Excitation" &&
         (parts.back() == "Frequency" || parts.back() == "Frequencies")))
      throw InputError("The entry <Study/Entry> = <" + entry +
                       "> cannot be varied by a study: the study sets the "
                       "frequency itself and reads its own section once.");
    if (values.empty())
      throw InputError("The entry <Study/Values> is empty; list the values "
                       "of <" +
                       entry + ">.");
    const std::vector<double> numbers = numeric_values();
    for (unsigned int i = 1; i < numbers.size(); ++i)
      if (!(numbers[i] > numbers[i - 1]))
        throw InputError("The entry <Study/Values> must increase strictly, "
                         "but its value <" +
                         values[i] + "> of <" + entry + "> follows <" +
                         values[i - 1] + ">.");
  }



  void
  StudyParameters::check_values(ParameterHandler &declarations) const
  {
    if (!enabled())
      return;
    // ParameterHandler checks a value against the entry's Pattern when it
    // is set. (Entering a subsection that does not exist creates it empty;
    // the entry is then undeclared.)
    const auto parts = Utilities::split_string_list(entry, '/');
    for (unsigned int i = 0; i + 1 < parts.size(); ++i)
      declarations.enter_subsection(parts[i]);
    for (const auto &value : values)
      {
        try
          {
            declarations.set(parts.back(), value);
          }
        catch (const ParameterHandler::ExcEntryUndeclared &)
          {
            throw InputError("The entry <Study/Entry> = <" + entry +
                             "> names no entry of the scene (harvester "
                             "--print-parameters lists them all).");
          }
        catch (const ParameterHandler::ExcValueDoesNotMatchPattern &e)
          {
            // deal.II's text: "The string <v> does not match the given
            // pattern <P>."; the pattern is the range.
            std::ostringstream text;
            e.print_info(text);
            const std::string message = text.str();
            const auto        begin   = message.find("pattern <");
            const auto        end     = message.rfind('>');
            const std::string pattern =
              (begin != std::string::npos && end > begin + 9) ?
                message.substr(begin + 9, end - begin - 9) :
                "see harvester --print-parameters";
            throw InputError(
              "The entry <Study/Values> has the value <" + value + "> for <" +
              entry + ">, outside the range of that entry: " + pattern + ".");
          }
      }
    for (unsigned int i = 0; i + 1 < parts.size(); ++i)
      declarations.leave_subsection();
  }
} // namespace ferroslosh
