#include <ferroslosh/sloshing/sloshing_assembly.h>

#include <deal.II/base/quadrature_lib.h>

#include <deal.II/fe/fe_values.h>

#include <cmath>

// The shape functions of SloshingAssembly::ScratchData; the terms are inline
// in the header, the assembly loop in sloshing_problem_assembly.cc.

namespace ferroslosh
{
  namespace SloshingAssembly
  {
    template <int dim>
    ScratchData<dim>::ScratchData(
      const typename DoFHandler<dim>::active_cell_iterator &reference_cell,
      const unsigned int                                    refinement,
      const double                                          cell_h)
      : N(QGauss<dim>(2).size())
      , G(N.size())
      , G_reference(N.size())
      , JxW(N.size())
      , JxW_reference(N.size())
      , reference_h(cell_h)
      , current_h(cell_h)
    {
      const FiniteElement<dim> &fe = reference_cell->get_fe();
      for (unsigned int a = 0; a < n; ++a)
        {
          for (unsigned int c = 0; c < dim; ++c)
            u_index[c][a] = fe.component_to_system_index(c, a);
          p_index[a] = fe.component_to_system_index(dim, a);
        }
      FEValues<dim> reference(fe,
                              QGauss<dim>(2),
                              update_values | update_gradients |
                                update_JxW_values);
      reference.reinit(reference_cell);
      reference_refinement = refinement;
      for (unsigned int q = 0; q < N.size(); ++q)
        {
          JxW_reference[q] = reference.JxW(q);
          for (unsigned int a = 0; a < n; ++a)
            {
              N[q][a]           = reference.shape_value(p_index[a], q);
              G_reference[q][a] = reference.shape_grad(p_index[a], q);
            }
        }
    }



    template <int dim>
    void
    ScratchData<dim>::set_refinement(const int refinement)
    {
      if (refinement == current_refinement)
        return;
      current_refinement    = refinement;
      const double gradient = std::ldexp(1., refinement - reference_refinement);
      const double weight =
        std::ldexp(1., dim * (reference_refinement - refinement));
      for (unsigned int q = 0; q < N.size(); ++q)
        {
          JxW[q] = JxW_reference[q] * weight;
          for (unsigned int a = 0; a < n; ++a)
            G[q][a] = G_reference[q][a] * gradient;
        }
      current_h = std::ldexp(reference_h, -refinement);
    }



    template struct ScratchData<2>;
    template struct ScratchData<3>;
  } // namespace SloshingAssembly
} // namespace ferroslosh
