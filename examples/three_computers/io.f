C     SUBROUTINE IO -- an input front end: the command DCIN smoothed by a
C     first-order filter (half the new sample each frame), passed on as DCS.
      SUBROUTINE IO
      DCS=DCS+0.5*(DCIN-DCS)
      RETURN
      END
