#ifndef ferroslosh_coupling_harvester_parameters_h
#define ferroslosh_coupling_harvester_parameters_h

#include <ferroslosh/core/parameters.h>
#include <ferroslosh/core/time_parameters.h>
#include <ferroslosh/coupling/study_parameters.h>
#include <ferroslosh/interface/interface_parameters.h>
#include <ferroslosh/magnetic/magnetic_parameters.h>
#include <ferroslosh/particles/particle_parameters.h>
#include <ferroslosh/sloshing/sloshing_parameters.h>

#include <string>
#include <vector>

namespace ferroslosh
{
  /**
   * Every section of a scene (DESIGN.md, "Inputs"). declare_parameters()
   * calls each component's; parse_parameters() reads them and checks what
   * no single section can: the magnets against the tank and each other, the
   * physics this version provides, the field line inside the domain.
   */
  struct HarvesterParameters
  {
    SceneParameters                       scene;
    GeometryParameters                    geometry;
    MagnetParameters                      magnet_parameters;
    MaterialParameters                    materials;
    MeshParameters                        mesh;
    MagneticParameters                    magnetics;
    InterfaceParameters                   interface;
    SloshingParameters                    flow;
    TimeParameters                        time;
    OutputParameters                      output;
    ParticleParameters                    particles;
    StudyParameters                       study;
    std::vector<MagnetParameters::Magnet> magnets;

    static void
    declare_parameters(ParameterHandler &prm);
    void
    parse_parameters(ParameterHandler &prm);

    /** Declare, read `filename` (with includes) and parse. */
    static HarvesterParameters
    read(const std::string &filename);

    /** Declare and parse the parameter text `prm_text` (tests, studies). */
    static HarvesterParameters
    from_string(const std::string &prm_text);
  };
} // namespace ferroslosh

#endif
