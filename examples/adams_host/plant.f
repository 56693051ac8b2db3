C     SUBROUTINE AIRSIM -- a first-order lag x' = -a x + a u simulated on a second
C     computer by the second-order Adams-Bashforth rule.
      SUBROUTINE AIRSIM
      XD=-A*X+A*U
      X=X+DT*(1.5*XD-0.5*XDP)
      XDP=XD
      RETURN
      END
