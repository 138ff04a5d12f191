! examples/fortran_bar.f90: a Fortran host that gives the body as its own
! arrays (mpsq_create_from_arrays) and couples its own force to it through
! an array it owns (mpsq_set_external_force, LAMMPS fix external style).
!
! A bar of 40 x 5 particles (D = 0.1 m), clamped at its left column, pushed
! up at its tip by 1 kN/m; the Fortran arrays are read by the library every
! step. Checks: the tip rises, the clamped column stays exactly at 0, the
! state view (pointers into the library) equals the copy into the host's
! array, and the same bar cut in two by the host's bond list leaves its
! clamped half exactly still. CTest fortran_bar (label unit).
program fortran_bar
  use, intrinsic :: iso_c_binding
  use mpsquake_f
  implicit none
  integer, parameter :: nx = 40, ny = 5, n = nx * ny
  real(c_double), target :: x(n), y(n), fx(n), fy(n)
  integer(c_int32_t), target :: mat(n), pairs(2, 16 * n)
  integer(c_int8_t), target :: fixed(n)
  type(mpsq_material), target :: soil(1)
  type(mpsq_body) :: body
  type(mpsq_options) :: opt
  type(mpsq_state_view) :: sv
  type(c_ptr) :: sim
  character(kind=c_char) :: err(512)
  real(c_double) :: uy(n), uy_cut(n)
  real(c_double), pointer :: view_uy(:)
  integer(c_int32_t), pointer :: view_id(:)
  integer :: i, j, a, c, np, np_cut, tip, fails
  integer(c_int) :: st

  fails = 0
  do j = 0, ny - 1
     do i = 0, nx - 1
        a = j * nx + i + 1
        x(a) = 0.05d0 + 0.1d0 * i
        y(a) = 0.05d0 + 0.1d0 * j
        mat(a) = 0
        fixed(a) = merge(1_c_int8_t, 0_c_int8_t, i == 0)
     end do
  end do
  tip = 2 * nx + nx                  ! the middle row's last particle, 1-based (identity tip - 1)
  soil(1) = mpsq_material(2000d0, 50d6, 75d6, 0d0)
  body%n = n
  body%x = c_loc(x)
  body%y = c_loc(y)
  body%material = c_loc(mat)
  body%materials = c_loc(soil)
  body%n_materials = 1
  body%D = 0.1d0
  body%re_over_D = 2.1d0
  body%period_x = 0
  body%fixed = c_loc(fixed)
  body%bonds = c_null_ptr
  body%n_bonds = 0
  body%rayleigh_f1_hz = 0
  body%rayleigh_f2_hz = 0
  body%dt_factor = 0.9d0
  body%duration = 0
  call mpsq_options_init(opt)

  call run(uy)
  if (.not. (uy(tip) > 1d-7)) call fail('the tip did not rise')
  do j = 0, ny - 1
     if (uy(j * nx + 1) /= 0) call fail('a clamped particle moved')
  end do

  ! the host's bond list: every pair closer than re but those across x = 2 m
  np = 0
  np_cut = 0
  do a = 1, n
     do c = a + 1, n
        if (hypot(x(c) - x(a), y(c) - y(a)) < 2.1d0 * 0.1d0) then
           np = np + 1
           if ((x(a) < 2d0) .eqv. (x(c) < 2d0)) then
              np_cut = np_cut + 1
              pairs(:, np_cut) = [a - 1, c - 1]
           end if
        end if
     end do
  end do
  body%bonds = c_loc(pairs)
  body%n_bonds = int(np_cut, c_size_t)
  call run(uy_cut)
  if (np_cut >= np) call fail('no bond was cut')
  do a = 1, n
     if (x(a) < 2d0 .and. uy_cut(a) /= 0) call fail('the clamped half moved though cut off')
  end do
  if (.not. (uy_cut(tip) > 1d-4)) call fail('the free half did not move')

  write (*, '(a,es12.5,a,es12.5,a,i0,a)') 'fortran_bar: tip uy ', uy(tip), ' m (whole), ', uy_cut(tip), &
       ' m (cut: ', np - np_cut, ' bonds left out)'
  if (fails > 0) stop 1

contains

  subroutine run(u)
    real(c_double), intent(out) :: u(n)
    integer :: k
    st = mpsq_create_from_arrays(body, opt, sim, err, int(size(err), c_size_t))
    if (st /= MPSQ_OK) then
       write (*, '(2a)') 'fortran_bar: create failed: ', mpsq_buffer_text(err)
       stop 1
    end if
    ! the force array is the host's, in the library's storage order
    st = mpsq_state(sim, sv)
    call c_f_pointer(sv%id, view_id, [n])
    fx = 0
    fy = 0
    do k = 1, n
       if (view_id(k) == tip - 1) fy(k) = 1000d0
    end do
    st = mpsq_set_external_force(sim, c_loc(fx), c_loc(fy), int(n, c_size_t))
    if (st == MPSQ_OK) st = mpsq_step(sim, 500_c_size_t)
    if (st /= MPSQ_OK) then
       write (*, '(2a)') 'fortran_bar: ', mpsq_error_text(sim)
       stop 1
    end if
    st = mpsq_copy_field(sim, MPSQ_FIELD_UY, u, int(n, c_size_t))
    ! the view (no copy, storage order) against the copy (identity order)
    st = mpsq_state(sim, sv)
    call c_f_pointer(sv%id, view_id, [n])
    call c_f_pointer(sv%uy, view_uy, [n])
    do k = 1, n
       if (view_uy(k) /= u(view_id(k) + 1)) call fail('the view and the copy differ')
    end do
    call mpsq_destroy(sim)
  end subroutine run

  subroutine fail(what)
    character(len=*), intent(in) :: what
    write (*, '(2a)') 'FAIL: ', what
    fails = fails + 1
  end subroutine fail
end program fortran_bar
