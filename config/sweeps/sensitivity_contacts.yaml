# Sensitivity of the paper study to a choice the paper does not state: contacts between unbonded
# discs (Fig. 8). The paper reports none and the study runs without them; with contacts on, thin
# gaps close under the 10 m/s pulse. The mode-based speeds see the initial state only, so the
# effect is on the signal estimators. Part of make run; results/paper/sensitivity.md is made from it.
name: sensitivity_contacts
base: ../paper/fig08.yaml
grid:
  contacts.enabled: [false, true]
seeds: [0, 1, 2, 3, 4]
alpha_rho: {source: calibration, route: admissible}
paper_assemblies: true
modal: false
moduli: false
fem: {enabled: false}
products: []
batch: 10
