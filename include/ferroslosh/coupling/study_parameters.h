#ifndef ferroslosh_coupling_study_parameters_h
#define ferroslosh_coupling_study_parameters_h

#include <ferroslosh/core/parameters.h>

#include <string>
#include <vector>

namespace ferroslosh
{
  /**
   * Section `Study`: a parametric design study of chapter 3 (Sec. 3.1,
   * Figs. 3.2-3.14; DesignStudy, doc/design_study.md). One entry of the
   * scene, named by its path, takes each of a list of values; for each the
   * resonance of the harvester is searched (ResonanceSearch) and the
   * resonant frequency and largest EMF RMS of both windings written to
   * study.csv. An empty `Entry` means no study.
   */
  struct StudyParameters
  {
    /** Path of the varied entry, "Section/Entry name" (any depth). */
    std::string entry = "";
    /** The values, as written in the parameter file (increasing). */
    std::vector<std::string> values;
    /** The scan covers [(1 - s) f_1, (1 + s) f_1] around Eq. (3.1). */
    double       scan_span       = 0.25;
    unsigned int scan_points     = 9;
    double       tolerance       = 0.02;
    double       candidate_ratio = 0.5;
    /** The winding(s) whose EMF RMS the search maximises. */
    enum class Winding
    {
      horizontal,
      vertical,
      both
    };
    Winding winding = Winding::both;

    /** True if the scene is a study (a non-empty `Entry`). */
    bool
    enabled() const;

    /** The values as numbers. */
    std::vector<double>
    numeric_values() const;

    static void
    declare_parameters(ParameterHandler &prm);
    /** Read the section and check what it alone can: a path with a
     * section, values given with an entry, increasing. */
    void
    parse_parameters(ParameterHandler &prm);

    /**
     * Check the entry and each value against the scene's declarations:
     * `declarations` is a ParameterHandler with the scene's entries
     * declared (its values are changed), the entry must be one of them and
     * each value must match its Pattern. DesignStudy parses the scene with
     * each value and so finds the values the scene refuses though the
     * Pattern accepts them (a fill deeper than the tank).
     */
    void
    check_values(ParameterHandler &declarations) const;
  };

  const std::vector<std::string> &option_names(StudyParameters::Winding);
} // namespace ferroslosh

#endif
