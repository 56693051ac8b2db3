      SUBROUTINE ALTHLD
C     The c172x autopilot's channel "Pitch altitude hold" (jsbsim 1.3.3,
C     aircraft/c172x/c172ap.xml) transcribed by hand into FORTRAN: its
C     small-signal statements about the trimmed operating point (4000 ft,
C     100 kt, altitude hold engaged), component by component, in the order
C     JSBSim runs them.  Properties no component writes are held there.
C
C     fcs/altitude-error: summer, setpoint - h-agl-ft, clipped to +-100
C     (inside the limits at the operating point)
      AERR = ASETP
C     fcs/alt-error-lag: lag_filter, c1 = 1 (FGFilter, eLag)
      ALAG = DT*C1/(2.+DT*C1)*(AERR + AERRP)
     1     + (2.-DT*C1)/(2.+DT*C1)*ALAG
      AERRP = AERR
C     fcs/hdot-command: scheduled_gain, its table at h-sl-ft = 4000 ft
      HDCMD = GS*ALAG
C     fcs/hdot-error: summer, hdot-command - h-dot-fps
      HDERR = HDCMD
C     fcs/ap-alt-hold-switch: ap/altitude_hold == 1 passes hdot-error
      SWOUT = HDERR
C     fcs/altitude-hold-pid: kp, ki, kd; <ki> has no type, so FGPID
C     integrates by second-order Adams-Bashforth; the derivative is the
C     backward difference; fcs/windup-trigger is 0 (integrating)
      PINT = PINT + PKI*DT*(1.5*SWOUT - 0.5*SWPREV)
      POUT = PKP*SWOUT + PINT + PKD*(SWOUT - SWPREV)/DT
      SWPREV = SWOUT
C     fcs/elevator: pure_gain -1, its output ap/elevator_cmd
      ELEV = -POUT
      RETURN
      END
