# Papers behind each study and the inconsistencies found in them, for the PDF report's
# closing table. Studies extend this file: add your paper under `studies` and one entry
# per inconsistency under `notes` (fields: study, issue, handling). Read by
# pipeline.reporting.pdf.load_paper_notes, which refuses unknown fields.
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
  baselines:
    title: Commercial arm baselines
    paper: "Beyond the papers: UR5e, KUKA LBR iiwa 14 R820 and Franka Panda (manufacturers' DH tables) on the papers' task sets"
  ik:
    title: Inverse kinematics benchmark
    paper: "Beyond the papers: IK solvers compared on every arm"
  fmu_check:
    title: FMU co-simulation check
    paper: "Beyond the papers: apple_pick trajectories co-simulated in an FMU (fmpy)"
  speed:
    title: Speed record
    paper: "Beyond the papers: every computing rate this run measured, beside the baseline the same job measured"
    lead: >-
      One row per measurement the run's jobs made (pipeline/reporting/speed.py reads them from the summaries; nothing
      is timed for this table): the batched IK engine against Peng et al.'s PSO, per-pose IPOPT and roboticstoolbox
      on the same seeded targets, with the ratio's 95 % interval where the baseline was sized for one; tomato_prune's
      posture search against the paper's penalty solver and the CasADi posture NLP's batched SQP against IPOPT;
      vine_prune's native OMPL planners against the paper's printed times (the paper's machine, not ours); and the
      design searches' evaluations per second, which have no baseline in the run (benchmarks/codesign.py measures
      the co-design loop against its first version, outside the run). Timings depend on the machine's load, which
      the jobs record; time and CPU time per rule are in Appendix D.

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
    handling: "sigma in degrees with alpha_n = 90 deg - |eps_n|; an unsolved pose gets alpha_n = 0 (where Algorithm 1's loop ends), the default. Two other readings of an unsolved pose are reported for the initial design, the paper's optimum and ours (pipeline/tomato_harvest/sigma.py): the band edge alpha = 60 deg of a search limited to 60-120 deg (adds 30 deg) and excluded (mean over the poses reached in the band). At the paper's optimum (full config, 1600 poses): 10.18 deg (alpha = 0), 5.61 deg (band edge), 2.46 deg (excluded); the printed 6.275 lies between the first two and is not reproduced by any. The front designs that dominate the paper's optimum under our model are listed as headline rows."
  - study: tomato_harvest
    issue: "Table 3: PSO mean fitness 8.88e-6 after 200 iterations, and almost the same 8.884e-6 from 200 to 5000 iterations, for five unnamed poses; the specified swarm (60 particles, lambda = 0.5, c1 = c2 = 2) from a random start stalls near 0.2 (m + rad)."
    handling: "Both readings run with the paper's swarm parameters unchanged (rule ik_benchmark, table3.csv and table3_path.csv): random start (the default) and along a path (Section 2.4: the desired posture 'dynamically and incrementally approaches the target posture'), seeded joint paths of 50 steps, each solve's swarm drawn within +-5 deg of the previous solution or of the previous exact posture. Starting near the answer lowers the mean fitness after 200 iterations from about 0.2 to 0.013 (near the previous solution) and 0.0042 (near the exact posture; 5 paths x 50 steps of at most 6.3 deg), but no solve reaches the 1e-5 threshold: the printed 8.88e-6 stays unexplained (a constant near the threshold for all caps suggests a stopped swarm or a different fitness unit)."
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
    issue: "Eq. 15 is a degree-6 polynomial; Eq. 12-14 with P = w would give degree 3."
    handling: "Default: the joint-box mean of det(J J^T); its form derived, a and b fitted (0.2393, 0.3457; printed 0.2164, 0.3659). The reading that gives the printed digits is the next note."
  - study: vine_prune
    issue: "Eq. 15's 15-digit coefficients a = 0.216436574907681, b = 0.365860471299765 are printed without the globalisation that gives them (Section 7 cites Gosselin and Angeles' workspace integrals, Eq. 12-14)."
    handling: "Derived with sympy (pipeline/vine_prune/symbolic.py) for Table 2's arm, c_i = cos q_i, s_i = sin q_i: det(J J^T) = l2^4 l3^2 s2^2 c4^2 + 2 l2^3 l3^3 c4^2 s2 (c2 c3 c4 - s2 s4) + l2^2 l3^4 c4^2 (s2^2 + 2 c2^2 c3^2 c4^2 - 2 c2 c3 c4 s2 s4), independent of q1 and l1 (only J'_T's three translational rows enter; the 0.44 m end-effector does not, Table 2 ends at the wrist centre); the map (q2, q3, q4) -> tool position has det = -l2 l3^2 c3 c4^2 (q1 held: it only rotates the arm). Gosselin-Angeles' workspace mean with that volume element, G = int det(J J^T) dW / int dW, dW = l2 l3^2 |c3| c4^2 dq2 dq3 dq4, over the iiwa ranges q2, q4 in +-120 deg, q3 in +-170 deg (Table 2's q4, zero at the 90-deg elbow): the odd terms vanish, the length factor cancels, and G = l2^2 l3^2 (a l2^2 + b l3^2) with a = <s2^2> [c4^4]/[c4^2] = 3(128 pi^2 - 8 sqrt(3) pi - 63) / (128 pi (8 pi - 3 sqrt(3))) = 0.43287314981536120, b = a + 2 <c2^2> ([|c3|^3]/[|c3|]) ([c4^6]/[c4^2]) = 0.73172094259952905 (<.> mean, [.] integral over the range). Half of these is 0.2164365749076806 and 0.3658604712997645: the printed a and b to all 15 digits (tests/test_vine_prune_readings.py). The factor 1/2 is not explained by the text (it is what a numerator integrated over half of one symmetric range, or a joint space counted twice in B, would give); it cannot move the Pareto front, since objective 1 = exp(-w) is monotone in w. Reported as reading workspace_mean (and workspace_measure, both indices with dW) with its own NSGA-II front; the printed a, b put Eq. 15's maximum on l2 + l3 = 1.4 m at (0.567, 0.833), the paper's point 1 (0.5553, 0.8442) is off its own Eq. 15 by 0.012 m. The default stays the joint-box mean (a = 1/4 - 27/(256 pi^2) = 0.2393, b = 0.3457): the printed digits are matched only up to the unexplained factor 2, the same measure does not give the paper's isotropy extreme (l3/l2 = 0.706 against 0.669; the default's 0.678), and main's headline values stay comparable; switching is one config line (vine_prune.indices.manipulability_form: workspace_mean)."
  - study: vine_prune
    issue: "Table 2 writes joint 4 as a4 = l3, theta4 = 0 (forearm at 90 deg to the upper arm at q4 = 0); Table 1 writes the forearm as d5 = l3 after a +-pi/2 twist (straight at q4 = 0, as the KUKA iiwa). The iiwa range +-120 deg is applied to both q4."
    handling: "One source: prubot_arm4.yaml is a view of prubot7.yaml (casadi_models/views.py: joints 1-4, the wrist centre d5 = l3 folded into row 4) with Table 2's q4 (zero shift 90 deg), the joint box behind the printed Eq. 15. With prubot7's q4 (reading q4_zero_straight) det(J J^T) keeps an l2^3 l3^3 term (c = 0.125) that Eq. 15 does not have, and a, b = 0.364, 0.548: Table 2's q4 is the paper's."
  - study: vine_prune
    issue: "Eq. 13-14 use |Det(J)| for the 3x4 J'_T."
    handling: "Read as sqrt(det(J J^T)); integrals over joints 2-4 (joint 1 leaves the singular values unchanged)."
  - study: vine_prune
    issue: "Table 1 twists of joints 2, 4, 6 are garbled; +pi/2 at joint 2 points the arm into the wall."
    handling: "prubot7: -pi/2 at joint 2, +pi/2 at 4 and 6 (straight zero posture, 0.10 m elbow-wall clearance); the arm section takes the same -pi/2 (a view of prubot7). Table 2's +pi/2 is reading twist2_plus90: the indices and the Pareto front are identical (the +pi/2 arm at q2 equals the -pi/2 arm at q2 + 180 deg, and det(J J^T) and the volume element depend on q2 through s2^2, c2^2, s2 c2 only), the cut-points are still reached (the IK ignores the wall) but the elbow passes 0.25 m behind the wall plane at q2 = 0, against the paper's reason for l1 = 0.45 m."
  - study: vine_prune
    issue: "Eq. 19 is handled by a penalty of unstated weight; the NSGA-II operators are not named."
    handling: "Eq. 19 as constraints g <= 0 (constrained dominance); SBX and polynomial mutation."
  - study: vine_prune
    issue: "'40 answers approximately satisfy l2 = l3 = 0.7 m' gives no tolerance."
    handling: "Counted with both lengths within 0.05 m (config), reported with that tolerance."
  - study: vine_prune
    issue: "Section 10-11 give no planner time limit, no cut-point coordinates (Fig. 12) and Fig. 15's Test 2 success only for Lazy RRT (~100 %) and KPIECE (~72 %); the abstract and Section 11.3 disagree on KPIECE's time (>= 5 s vs >= 15 s)."
    handling: "All eight planners run in OMPL's C++ (system libompl 1.5.2); each query is seeded and stops at a validity-check or sample budget (reproducible) with a time cap; planners are ranked by success and validity checks, not by time; seeded cut-points; only the quoted values are compared."
  - study: tomato_prune
    issue: "Both 89.94 % (Section 5.3, Fig. 8) and 89.98 % (Fig. 6, Conclusions) are quoted for the reachability at the optimum; the Fig. 7 plateau (88.15 %) at the same optimum differs from both."
    handling: "One v is computed at the paper's design and shown beside all three values; the Fig. 7 plateau is read as the mean v for d1max in 895-970 mm."
  - study: tomato_prune
    issue: "Fig. 7 shows v falling for d1max > 970 mm, but a longer slide only adds admissible postures, so the true v cannot fall."
    handling: "v is computed exactly (any admissible posture within the limits) and is monotone; the drop is attributed to the paper's local solver (its penalty + golden + Powell method, run as a baseline, misses reachable postures)."
  - study: tomato_prune
    issue: "Eq. 12-13 maximise alpha = acos(l . z) literally (-> 180 deg, tool along the branch), against Eq. 16 (alpha in 90 +- 60 deg) and Section 2.4 (largest angle between shear plane and branch). Eq. 3-4 and 10 are garbled (d3 cos(theta2) for a sine, theta1 for theta2, slide along x)."
    handling: "The acute line angle 90 - |alpha - 90| is maximised; the posture family is re-derived from the Table 1 DH product (pipeline/tomato_prune/geometry.py) and checked by FK round trips."
  - study: tomato_prune
    issue: "No base position, task-space box or list of the 210 branch directions is given."
    handling: "Assumed (config comments, summary assumptions): stems 457.5 mm from the slide axis, 1000 mm of row, base 1000 mm above the ground, 7 opening angles 30-90 deg x 30 azimuths."
  - study: tomato_prune
    issue: "v at the paper's design 97.7 % (ours) vs 89.98 %; designed lengths ~1080 / 800 vs 953.149 / 632.320 mm; the task-space geometry is not stated."
    handling: "Sensitivity table over the readings (tomato_prune.sensitivity). Only the base height moves v through 90 % (base 750 mm: 80 %, 800 mm: 93 %), with longer designs there; no reading gives both; the paper's own solver reaches ~73 % where the map reaches 97.5 %."
  - study: tomato_prune
    issue: "Section 4's minimax is not written out (objective, kept forms)."
    handling: "CasADi LP with the optimal postures fixed (lands on the search bounds: the squarest posture of many forms sits at a slide end) and the coupled epigraph NLP with free postures, beside the map design and a closed-form brute force. The coupled NLP is local: each form's admissible slide positions form several intervals, and IPOPT keeps the one it starts in (from the posture-optimal postures it stopped 3-9 % above the brute force). It is therefore started from the all-reachable front found with the posture NLP as oracle (smallest d1max with d4max at its bound, then bisection in d4max on a d1max grid), whose postures lie in the right intervals; from there it reaches the brute force within its 1 mm slide grid on the forms reached at the search bounds. The front is only as good as its local oracle: on a 1000-form subsample (forms reached at the paper's design) the posture NLP, which maximises the line angle, found no in-band posture for a few forms below d1max = 954 mm although the brute force keeps them all at 945 / 618.5 mm, and IPOPT started there stopped at its iteration limit (1.5 % above the brute force). In that case the summary reports the front, and the row's note gives its gap to the brute force."
  - study: baselines
    issue: "Franka publishes the Panda's zero posture (flange at 88, 0, 926 mm) as the DH reference, but its joint-4 range -176..-4 deg excludes q4 = 0."
    handling: "The zero posture is used only for the FK check of the arm file (tests/test_baselines_arms.py); every IK keeps the published ranges."
  - study: baselines
    issue: "Molaei & Ghatrehsamani base Prubot on the KUKA LBR iiwa but with l2 = l3 = 0.7 m; the iiwa 14 has 0.42 and 0.40 m."
    handling: "The iiwa 14 is evaluated as built with the paper's 0.44 m shears and Prubot's shoulder placement; its arm-section isotropy is computed with vine_prune's index functions."
