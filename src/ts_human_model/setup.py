from glob import glob

from setuptools import find_packages, setup

package_name = 'ts_human_model'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config', glob('config/*.yaml')),
        ('share/' + package_name + '/urdf', glob('urdf/*.urdf')),
    ],
    package_data={package_name: ['marker_maps/*.yaml']},
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='ts-imitation maintainers',
    maintainer_email='maintainers@ts-imitation.invalid',
    description='49-DOF human model, marker IK, effort/discomfort and C3D import.',
    license='Apache-2.0',
    extras_require={'test': ['pytest']},
    entry_points={
        'console_scripts': [
            'human_model = ts_human_model.human_model_node:main',
            'c3d_to_bag = ts_human_model.c3d_to_bag:main',
            'human_model_urdf = ts_human_model.urdf_cli:main',
        ],
    },
)
