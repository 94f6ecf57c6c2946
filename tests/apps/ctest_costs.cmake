# Included by ctest after the discovered GoogleTest cases (TEST_INCLUDE_FILES): the longest
# application tests, with their seconds measured (ctest -j 2, load ~11, 2026-12-17) as COST, so
# that `ctest -j 2` starts them first and the short ones fill the two jobs to the end. Without it
# a clean build tree (no Testing/Temporary/CTestCostData.txt) runs them in the order of their
# numbers, the resume tests among the last. Only the order changes; a name not found (a test
# renamed) is ignored by ctest. A parametrised case's name ends in its GetParam() note.
set_tests_properties([=[Signals/DamBreakSignal.StopsCleanlyWithACheckpointAndResumesToTheSameEnd/SIGTERM  # GetParam() = 15]=] PROPERTIES COST 23)
set_tests_properties([=[Signals/DamBreakSignal.StopsCleanlyWithACheckpointAndResumesToTheSameEnd/SIGINT  # GetParam() = 2]=] PROPERTIES COST 21)
set_tests_properties([=[Corner.MirrorsKeepTheirFluidAtThirtyTwoAcross]=] PROPERTIES COST 22)
set_tests_properties([=[HybridGraded.ShiftAlongTheFlowLeavesTheStraightChannelsLayer]=] PROPERTIES COST 22)
set_tests_properties([=[TankResume.KilledWithSigkillAndResumedMatchesTheUninterruptedRunBitwise]=] PROPERTIES COST 14)
set_tests_properties([=[VerifyRotatingDisk.BroadsidePressureNeedsTheIncrementalCorrection]=] PROPERTIES COST 13)
set_tests_properties([=[Cylinder.CoarseDragWithinTenPercentAndQuiet]=] PROPERTIES COST 13)
set_tests_properties([=[TankQuasiStatic.TinyRunWritesTheRunsColumnsAndKeys]=] PROPERTIES COST 13)
set_tests_properties([=[TankQuasiStatic.TinyRunWithAFlatTorqueButLargeResidualDoesNotStop]=] PROPERTIES COST 13)
set_tests_properties([=[DamBreak.SolverChangesPpeTimeNotPhysics]=] PROPERTIES COST 12)
set_tests_properties([=[DamBreakReuse.TenStepsStayWithinTheBoundOfAFullSetup]=] PROPERTIES COST 12)
set_tests_properties([=[TankTorque.CircularCouetteViscousTorqueIsAnalyticAndConverges]=] PROPERTIES COST 12)
set_tests_properties([=[HybridFlow.PoiseuilleInStraightSectionSecondOrder]=] PROPERTIES COST 10)
set_tests_properties([=[Methods/HybridKill.KilledWithSigkillAndResumedMatchesTheUninterruptedRunBitwise/hybrid  # GetParam() = "hybrid"]=] PROPERTIES COST 10)
set_tests_properties([=[DamBreakResume.KilledWithSigkillAndResumedMatchesTheUninterruptedRunBitwise]=] PROPERTIES COST 10)
set_tests_properties([=[HybridShift.BoundedShiftKeepsTheMixingOfAStraightChannel]=] PROPERTIES COST 10)
set_tests_properties([=[TankResume.SigtermStopsWithACheckpointAndASummaryAndResumesToTheSameEnd]=] PROPERTIES COST 9)
set_tests_properties([=[DamBreakResume.MirrorWallsKilledAndResumedMatchesTheUninterruptedRunBitwise]=] PROPERTIES COST 8)
set_tests_properties([=[Methods/HybridKill.KilledWithSigkillAndResumedMatchesTheUninterruptedRunBitwise/mc  # GetParam() = "mc"]=] PROPERTIES COST 7)
set_tests_properties([=[Hydrostatic.JitteredColumnWithTheSurfaceThresholdBelowTheSecondRow]=] PROPERTIES COST 6)
set_tests_properties([=[TankResume.SteadinessDetectorContinuesAcrossAResume]=] PROPERTIES COST 5)
set_tests_properties([=[DamBreak.HydrostaticBulkStill]=] PROPERTIES COST 5)
set_tests_properties([=[DamBreak.HydrostaticColumnAtRest]=] PROPERTIES COST 5)
