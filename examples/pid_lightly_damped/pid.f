C     SUBROUTINE PID -- proportional, integral by Tustin's (trapezoidal) rule,
C     derivative by the backward difference.  YC and Y are the inputs, U the output.
      SUBROUTINE PID
      E=YC-Y
      XI=XI+0.5*DT*(E+EP)
      ED=(E-EP)/DT
      EP=E
      U=GP*E+GI*XI+GD*ED
      RETURN
      END
