"""sos_mj: MuJoCo simulator and planning stack for a UAV-assisted UGV."""
