# Papers behind each study and the inconsistencies found in them, for the PDF report's
# closing table. Studies extend this file: add your paper under `studies` and one entry
# per inconsistency under `notes` (fields: study, issue, handling). Read by
# pipeline.report_pdf.load_paper_notes, which refuses unknown fields.
studies:
  arms:
    title: Arm models
    paper: "All four papers: DH tables of the arms, as data in casadi_models/arms/*.yaml"
  tomato_harvest:
    title: Tomato harvesting arm
    paper: "Peng et al., Structural Parameter Optimization of a Tomato Robotic Harvesting Arm: Considering Collision-Free Operation Requirements, Plants 2024, 13, 3211"
  tomato_prune:
    title: Tomato pruning arm
    paper: "Ma et al., Optimized Design of Robotic Arm for Tomato Branch Pruning in Greenhouses, Agriculture 2024, 14, 359"
  apple_pick:
    title: Apple picking arm
    paper: "Guo et al., Design and Experiment of Clamping-Pull-Off Apple Picking Robot, INMATEH 71 (2023)"
  vine_prune:
    title: Grapevine pruning arm
    paper: "Molaei & Ghatrehsamani, Kinematic-Based Multi-Objective Design Optimization of a Grapevine Pruning Robotic Manipulator, AgriEngineering 2022, 4, 606-625"
  ik:
    title: Inverse kinematics benchmark
    paper: "Beyond the papers: IK solvers compared on every arm"
  fmu_check:
    title: FMU co-simulation check
    paper: "Beyond the papers: apple_pick trajectories co-simulated in an FMU (fmpy)"

notes:
  - study: tomato_harvest
    issue: "The end-effector frame is defined as Y_e = X_e x Z_e, which gives a left-handed frame (det = -1)."
    handling: "A rotation matrix needs Y_e = Z_e x X_e; the pipeline uses the right-handed frame."
  - study: tomato_harvest
    issue: "The text's arm length L = 403.3507 mm does not equal the sum of the links 122.3 + 363.3 + 600 + 287 = 1372.6 mm; Table 4 says 1372.9 mm."
    handling: "Link lengths come from the link parameters (sum 1372.6 mm); the printed 403.3507 mm and 1372.9 mm are shown beside ours, not used as inputs."
  - study: tomato_harvest
    issue: "The workspace Z range 497-977 mm is stated without its reference."
    handling: "Read as the ripe-fruit band 1150-1630 mm above the ground minus the 653 mm base height."
  - study: tomato_harvest
    issue: "Table 4 prints d3 = 363.6 mm, the text and the conclusions 363.3 mm."
    handling: "363.3 mm (text) is used as the paper's optimum; the headline shows the Table 4 sum 1372.9 mm beside our sum."
  - study: tomato_harvest
    issue: "Eq. 11 is garbled and sigma = 6.275 has no unit."
    handling: "sigma in degrees with alpha_n = 90 deg - |eps_n|; an unsolved pose gets alpha_n = 0 (where Algorithm 1's loop ends)."
  - study: tomato_harvest
    issue: "Fig. 3a (peduncle regions), the 12 points of Fig. 8 and the filter of 'unreasonable' peduncles are not given."
    handling: "Our definitions (config and summary assumptions): 90-degree sectors about the stem; 12 corner points; vectors near the stem dropped."
  - study: tomato_harvest
    issue: "Algorithm 1's inner loop is garbled; the initial d7 = 400.3 mm lies outside the Eq. 14 bound 275-300 mm."
    handling: "Continuous free angle about y_e in widening bands (the discrete loop is run too); the initial design is evaluated, not optimised from."
  - study: tomato_prune
    issue: "The text of Fig. 6 and Fig. 7 swaps which length is held fixed (d1 'fixed at 632.320', d4 'fixed at 953.149')."
    handling: "The optimum is taken as d1max = 953.149 mm, d4max = 632.320 mm, consistent with the optimisation result."
  - study: tomato_prune
    issue: "Both 89.94 % and 89.98 % are quoted for the same success rate."
    handling: "The headline row's note names which of the two quoted values it is compared with."
  - study: apple_pick
    issue: "The workspace extents reported from the closed-form position (Eq. 3) are not derived in the text."
    handling: "Eq. 3 is checked against the DH product of Table 2 and the extents against our own Monte Carlo; differences are explained, not tuned away."
  - study: vine_prune
    issue: "Eq. 15 gives the globalised manipulability as a closed form without derivation (garbled in the text copy)."
    handling: "Derived from the manipulability definition on the Jacobian of the arm model, not copied; the vine_prune summary states how it is evaluated."
