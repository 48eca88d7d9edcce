"""
A nonlinear simulation of the CH-54
===================================

The paper's CH-54 (620 slug) with an empty conex box (46.6 slug) at 100 kt on a 200 ft tether,
released from trim with the load swung 0.01 rad aft and sideways.  The first-principles model is
integrated without linearization; the modes measured from the time history are set beside the
eigenvalues of the linear model.
"""
import slingstab
from slingstab.simulation import simulate_response

veh = slingstab.Vehicle.ch54()
point = veh.point("200 ft")
result = simulate_response(*point.params, perturb={"delta": 0.01, "epsilon": 0.01}, duration=20.0, vehicle=veh)
fig = result.plot(title="CH-54, 200 ft tether, 100 kt")

# %%
# Predicted (linear model) and measured (nonlinear simulation) dominant eigenvalues, converted
# from the paper's time unit v/g to seconds:
for name, fit in result.fits.items():
    predicted, measured = fit.predicted / result.time_scale, fit.measured / result.time_scale
    print(f"{name:12s}  predicted {predicted.real:+.5f} ± {predicted.imag:.5f}i 1/s   "
          f"measured {measured.real:+.5f} ± {measured.imag:.5f}i 1/s")
print(result.verdict.text)
