# The design constants of the two-mass model (paper Table II). In a request, 0 means
# "use the design node's parameter of the same name"; in a response, the values actually used.
float64 k_loa        # load factor: design load P = k_loa * m_b * g [-]
float64 k_act        # designer's actuator constant of eq. (16)/(17) [-]
float64 n            # end-fixity coefficient of Euler buckling [-]
float64 rho_fra      # frame density [kg/m^3]
float64 e            # Young's modulus of the frame E [N/m^2]
float64 lacc_ratio   # acceleration distance over leg length l_acc / l [-]
float64 g            # gravitational acceleration [m/s^2]
float64 k_saf        # strict sizing's safety factor: P_buc >= k_saf * each leg load [-]
float64 k_foot       # stiffness of a pad under the foot, in series with the leg [N/m]; 0: none
                     # (in a request, 0 takes the node's parameter, whose default is no foot)
float64 zeta_foot    # damping ratio of the foot's ground contact on the striking mass [-]
