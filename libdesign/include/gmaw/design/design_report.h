#pragma once
// gmaw-design --report R.html: the design's evidence as one HTML page
// (html_report.h), and its figures, built here so that the end-to-end
// report can draw them again from a ControllerDesign:
//   - the root locus of each phase over Kp at the chosen zeros and N, with
//     the settling region and the chosen closed-loop poles, in the s-plane
//     (continuous design) and in the z-plane (the loop the firmware runs);
//   - the step and ramp responses of each phase, continuous and discrete,
//     and the current's slope after a phase change, with the band and the
//     settling time asked;
//   - the switched closed loop: E_W, I_W and U_arc over a few cycles (the
//     paper's figure 35);
//   - the robustness histograms: settling time and dI/dt error over the
//     Monte Carlo's models.

#include <string>

#include "gmaw/design/controller_design.h"
#include "gmaw/design/design_file.h"
#include "gmaw/design/pid_design.h"
#include "gmaw/design/schedule_design.h"
#include "gmaw/design/time_response.h"
#include "gmaw/design/vrft_design.h"
#include "gmaw/report/gnuplot_figure.h"
#include "gmaw/report/html_report.h"

namespace gmaw {

Figure RootLocusFigure(const ControllerDesign& design, Phase phase,
                       DesignDomain domain);
Figure ResponseFigure(const ControllerDesign& design, Phase phase);
// The closed loop's log from `start_s` over `duration_s` (default: three
// cycles from the second arc on). Throws std::invalid_argument if the
// design carries no closed-loop simulation.
Figure ClosedLoopTraceFigure(const ControllerDesign& design, double start_s = -1,
                             double duration_s = -1);
// Throws std::invalid_argument if the design carries no robustness result.
Figure RobustnessHistogramFigure(const ControllerDesign& design);

// The tracking error i_ref - i at the end of a ramp of `duration_s` (the
// phase's length in the weld, not the infinite-time alpha/Kv).
double RampErrorAtEnd_A(const TransferFunction& closed_loop, double slope_A_per_s,
                        double duration_s);

// Bode plot of a phase's loop L = C G in discrete time (the firmware's,
// up to the Nyquist frequency) and in continuous time: |L| in dB and its
// phase, the gain and phase crossovers marked with their margins.
Figure BodeFigure(const ControllerDesign& design, Phase phase);

// What a reader wants first: the verdict, each phase's gains (standard
// form and the firmware's discrete coefficients), settling against the
// spec, margins. The pipeline's report opens with it too.
void AddDesignSummary(HtmlReport& report, const ControllerDesign& design);

// gmaw-design --from-logs: the VRFT gains and what the data say of them;
// with `verified` (the VRFT gains judged on a model) their verification,
// beside `model_based` (the model's own design) when given.
void AddVrftSection(HtmlReport& report, const VrftDesign& vrft, const ControllerDesign* verified,
                    const ControllerDesign* model_based);

// A gain schedule (schedule_design.h): the verdict per grid point, the
// checks between them and the ramp; figures of Kp, Ti and Td per phase
// against the set-point (the grid points' designs, the interpolated
// coefficients' gains between them, the between-checks marked, a miss
// apart), and of the ramp's dI/dt error per phase in its windows along
// the ramp with the tolerance.
Figure ScheduleGainsFigure(const ScheduleDesign& schedule, Phase phase);
// Throws std::invalid_argument if the schedule carries no ramp.
Figure ScheduleRampFigure(const ScheduleDesign& schedule);
void AddScheduleSection(HtmlReport& report, const ScheduleDesign& schedule);

// The whole page: verdict, per-phase tables, every figure above.
HtmlReport DesignReport(const ControllerDesign& design,
                        const DesignSources& sources);
void WriteDesignReport(const std::string& path, const ControllerDesign& design,
                       const DesignSources& sources);

}  // namespace gmaw
