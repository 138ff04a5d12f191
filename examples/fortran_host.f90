! examples/fortran_host.f90: a Fortran host that owns its time loop and
! embeds the mpsquake kernels through the C API (module mpsquake_f).
!
!   fortran_host SCENE OUT [key=value ...]
!
! It builds the soil column of SCENE (e.g. cases/column-1d.toml) with the
! overrides, drives the column's viscous base with a Ricker wavelet it
! computes itself (the incident velocity e'(t) = A (t - t0) exp(-s^2),
! s = pi fc (t - t0), passed before every step through mpsq_set_base_input),
! reads the surface receiver's record back after every step (a view into
! the library's arrays, valid until the next step: each new sample is
! copied out at once) and writes it to OUT, one row per sample: t, then
! acceleration, velocity and displacement in x and y, 17 significant digits
! (a double read back from them is the same double).
!
! The wavelet is the scene's [input.x] Ricker (A = 1 m/s2, fc = 4 Hz,
! t0 = 0.5 s) in the same order of operations as sim/motion.cpp, so the
! record is bitwise the one `mpsquake run SCENE` writes into result.h5:
! tests/capi/run_host_check.sh checks this (CTest fortran_host_column).
program fortran_host
  use, intrinsic :: iso_c_binding
  use mpsquake_f
  implicit none
  integer, parameter :: max_ov = 16
  character(len=4096) :: scene_path, out_path
  character(kind=c_char, len=256), target :: ov_text(max_ov)
  type(c_ptr) :: ov_ptr(max_ov)
  character(kind=c_char) :: err(1024)
  type(mpsq_options) :: opt
  type(mpsq_receiver_view) :: rv
  type(c_ptr) :: sim
  real(c_double), pointer :: t(:), acc(:), vel(:), disp(:)
  real(c_double) :: v
  integer(c_int) :: st
  integer :: n_ov, k, nseen, nrec, i, u
  integer(c_size_t) :: ns

  if (command_argument_count() < 2) then
     write (*, '(a)') 'usage: fortran_host SCENE OUT [key=value ...]'
     stop 2
  end if
  call get_command_argument(1, scene_path)
  call get_command_argument(2, out_path)
  n_ov = min(max_ov, command_argument_count() - 2)
  do k = 1, n_ov
     call get_command_argument(k + 2, ov_text(k))
     ov_text(k) = trim(ov_text(k)) // c_null_char
     ov_ptr(k) = c_loc(ov_text(k))
  end do

  write (*, '(a,i0)') 'fortran_host: mpsquake C API version ', mpsq_version()
  call mpsq_options_init(opt)
  opt%threads = 2               ! the library's own oneTBB executor, 2 workers
  opt%host_base_input = 1       ! this program drives the base
  st = mpsq_create_from_file(trim(scene_path) // c_null_char, ov_ptr, int(n_ov, c_size_t), opt, sim, &
                             err, int(size(err), c_size_t))
  if (st /= MPSQ_OK) then
     write (*, '(a,i0,2a)') 'fortran_host: create failed (status ', st, '): ', mpsq_buffer_text(err)
     stop 1
  end if

  open (newunit=u, file=trim(out_path), status='replace', action='write')
  write (u, '(a)') '# t ax ay vx vy dx dy (surface receiver; s, m/s2, m/s, m)'
  nseen = 0
  ! the host's time loop
  do while (mpsq_over(sim) == 0)
     v = ricker_velocity(1.0_c_double, 4.0_c_double, 0.5_c_double, mpsq_time(sim))
     st = mpsq_set_base_input(sim, v, v)
     if (st == MPSQ_OK) st = mpsq_step(sim, 1_c_size_t)
     if (st /= MPSQ_OK) then
        write (*, '(3a)') 'fortran_host: ', mpsq_error_text(sim)
        stop 1
     end if
     st = mpsq_receivers(sim, rv)
     ns = rv%n_samples
     nrec = int(rv%n_receivers)
     if (nrec < 1 .or. ns <= nseen) cycle
     call c_f_pointer(rv%t, t, [ns])
     call c_f_pointer(rv%acc, acc, [2 * nrec * ns])
     call c_f_pointer(rv%vel, vel, [2 * nrec * ns])
     call c_f_pointer(rv%disp, disp, [2 * nrec * ns])
     do k = nseen + 1, int(ns)
        i = (k - 1) * nrec * 2   ! receiver 0 (the surface), x at i + 1, y at i + 2
        write (u, '(7es25.16e3)') t(k), acc(i + 1), acc(i + 2), vel(i + 1), vel(i + 2), disp(i + 1), disp(i + 2)
     end do
     nseen = int(ns)
  end do
  close (u)
  write (*, '(a,i0,a,es12.5,a)') 'fortran_host: ', nseen, ' samples to t = ', mpsq_time(sim), ' s written'
  call mpsq_destroy(sim)

contains

  !> The Ricker wavelet's velocity (sim/motion.cpp, make_ricker), 0 before t = 0.
  pure function ricker_velocity(a, fc, t0, tt) result(vel_)
    real(c_double), intent(in) :: a, fc, t0, tt
    real(c_double) :: vel_, s
    real(c_double), parameter :: pi = 3.141592653589793_c_double
    if (tt < 0) then
       vel_ = 0
       return
    end if
    s = pi * fc * (tt - t0)
    vel_ = a * (tt - t0) * exp(-(s * s))
  end function ricker_velocity
end program fortran_host
