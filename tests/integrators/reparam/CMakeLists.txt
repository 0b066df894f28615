# Reparameterised visibility (issue 10) building blocks: the rotation of Eq. 29 and the
# von Mises–Fisher kernel of §4.2 / Appendix D.
psdr_add_test(test_reparam_rotation test_rotation.cpp LIBS psdr_ad psdr_core)
psdr_add_test(test_reparam_von_mises_fisher test_von_mises_fisher.cpp LIBS psdr_ad psdr_core)
# The reparameterised estimator (--boundary reparam) against finite differences.
psdr_add_test(test_reparam_visibility test_reparam_visibility.cpp LIBS psdr_test_support)
psdr_add_test(test_reparam_occluder_selection test_occluder_selection.cpp LIBS psdr_integrators)
psdr_add_test(test_reparam_sampling test_reparam_sampling.cpp LIBS psdr_test_support)
# The vMF convolution of large emitter integrals (§4.2); the slow one runs 4096 seeds.
psdr_add_test(test_reparam_convolution test_reparam_convolution.cpp LIBS psdr_test_support)
psdr_add_test(test_reparam_convolution_slow test_reparam_convolution_slow.cpp LIBS psdr_test_support LABELS slow)
