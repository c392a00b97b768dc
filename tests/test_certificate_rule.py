"""The certificate rule of the optimiser (one function, used by optimize)."""


def test_certificate_rule_refuses_degenerate_and_far_points():
    from layout_opt.optimize import certificate_holds

    assert certificate_holds(0.0, 1e-6, degenerate=False)
    assert not certificate_holds(0.0, 1e-6, degenerate=True)  # an infimum creeping to rank loss is no optimum
    assert not certificate_holds(1e-3, 1e-6, degenerate=False)
    assert not certificate_holds(None, 1e-6, degenerate=False)
